"""Rigid-body collisions through pymunk: one ``pymunk.Space`` per world.

One space per world (rather than one space holding every world, far apart) keeps each world's
contact solving independent of what else is in the batch, which is what makes a world's trajectory
identical whether it runs alone or as one of a hundred. Velocities go in and positions come out in
bulk through ``pymunk.batch``.

Robots are velocity-controlled discs with infinite moment of inertia: collisions push them but never
spin them (their heading is the unicycle's, kept outside pymunk). A circular arena wall is a ring of
static segments whose inner edge lies on ``arena_radius``; every other wall and every obstacle is a
static capsule of :mod:`swarmbt.world.arena` (a pymunk segment with its half-width as radius, or a
circle for a disc).
"""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING, Any

import numpy as np
import pymunk
import pymunk.batch as pb
from numpy.typing import NDArray

from swarmbt import pmath

if TYPE_CHECKING:
    from swarmbt.world.arena import Capsules

WALL_SEGMENTS = 192
WALL_THICKNESS = 0.02
_WALL_SIN, _WALL_COS = pmath.sincos(2.0 * np.pi * np.arange(WALL_SEGMENTS) / WALL_SEGMENTS)
_WALL_CORNERS = np.stack([_WALL_COS, _WALL_SIN], axis=1)  # on the unit circle, anticlockwise


class Physics:
    """Bodies of every world of a batch; :meth:`step` advances the worlds flagged active."""

    def __init__(
        self,
        positions: NDArray[np.float64],
        *,
        arena_radius: float | None,
        body_radius: float,
        substeps: int,
        capsules: Capsules | None = None,
    ) -> None:
        """``arena_radius``: the circular wall's radius, or ``None`` for an arena whose wall is among
        the ``capsules`` (the static obstacles of :func:`swarmbt.world.arena.capsules_of`)."""
        self.worlds, self.n, _ = positions.shape
        self.substeps = substeps
        self.body_radius = body_radius
        self.spaces: list[pymunk.Space] = []
        self._vel_flags = pb.BodyFields.VELOCITY
        self._pos_flags = pb.BodyFields.POSITION
        self._force_flags = pb.BodyFields.FORCE
        self._out = pb.Buffer()
        self.floor_seconds = 0.0  # time spent inside pymunk's own step (the benchmark's floor)
        self.timed = False
        slots: list[NDArray[np.intp]] = []  # native body slot of each robot
        records: list[int] = []  # bodies pymunk reports (robots plus the static body)
        for w in range(self.worlds):
            space, w_slots, w_records = self._make_space(positions[w], arena_radius, body_radius, capsules)
            self.spaces.append(space)
            slots.append(w_slots)
            records.append(w_records)
        if len(set(records)) > 1:
            raise RuntimeError("worlds of one batch must hold the same bodies")
        self._records = records[0] if records else 0
        self._slots = np.stack(slots) if slots else np.zeros((0, self.n), dtype=np.intp)
        self._world_idx = np.arange(self.worlds)[:, None]
        # pymunk usually lists every world's robots as one run of consecutive slots; then robot
        # order and slot order are one slice apart and the per-step scatter and gather are views
        self._run: slice | None = None
        if self.worlds and self.n:
            lo = int(self._slots[0, 0])
            if np.array_equal(self._slots, np.broadcast_to(np.arange(lo, lo + self.n), self._slots.shape)):
                self._run = slice(lo, lo + self.n)
        self._cmd = np.zeros((self.worlds, self._records, 2), dtype=np.float64)
        self._start = np.zeros((self.worlds, self._records, 4), dtype=np.float64)
        self._force = np.zeros((self.worlds, self._records, 2), dtype=np.float64)
        # one spare record: Chipmunk's array push grows the array when it becomes full, and this
        # memory belongs to NumPy, so it must never fill
        self._pos_store = np.zeros((self.worlds, self._records + 1, 2), dtype=np.float64)
        self._pos = self._pos_store[:, : self._records]
        layout = pb.get_body_layout(pb.BodyFields.VELOCITY | pb.BodyFields.FORCE)
        if layout[pb.BodyFields.VELOCITY][0] != 0 or layout[pb.BodyFields.FORCE][0] != 2:
            raise RuntimeError("unexpected pymunk.batch layout for velocity and force")
        self._driver: _PublicDriver | _DirectDriver
        try:
            self._driver = _DirectDriver(self)
        except (ImportError, AttributeError):  # a pymunk without these internals: same maths, slower
            self._driver = _PublicDriver(self)

    def _timed_step(self, step: Any, dt: float) -> None:
        t0 = time.perf_counter()
        step(dt)
        self.floor_seconds += time.perf_counter() - t0

    def _make_space(
        self,
        positions: NDArray[np.float64],
        arena_radius: float | None,
        body_radius: float,
        capsules: Capsules | None = None,
    ) -> tuple[pymunk.Space, NDArray[np.intp], int]:
        space = pymunk.Space()
        space.iterations = 10
        space.damping = 0.0  # velocity comes from the motor force alone (see step)
        space.collision_slop = 0.05 * body_radius
        space.collision_bias = pow(1.0 - 0.5, 60.0)
        if arena_radius is not None:
            self._add_ring(space, arena_radius)
        if capsules is not None:
            self._add_capsules(space, capsules)
        ids = []
        for i in range(positions.shape[0]):
            body = pymunk.Body(1.0, math.inf)
            body.position = (float(positions[i, 0]), float(positions[i, 1]))
            shape = pymunk.Circle(body, body_radius)
            shape.friction = 0.0
            shape.elasticity = 0.0
            space.add(body, shape)
            ids.append(body.id)
        buf = pb.Buffer()
        pb.get_space_bodies(space, pb.BodyFields.BODY_ID, buf)
        native = np.frombuffer(buf.int_buf(), dtype=np.uintp)
        # pymunk reports bodies in its own order, the static body among them: map robots to slots
        slot_of = {int(b): k for k, b in enumerate(native)}
        slots = np.asarray([slot_of[int(b)] for b in ids], dtype=np.intp)
        return space, slots, len(native)

    @staticmethod
    def _add_ring(space: pymunk.Space, arena_radius: float) -> None:
        """The circular wall: ``WALL_SEGMENTS`` static segments around the origin."""
        ring = arena_radius + WALL_THICKNESS / 2.0
        # chord midpoints sit slightly inside the circle; push vertices out so the inner edge never
        # comes closer than arena_radius
        ring /= float(pmath.cos(np.pi / WALL_SEGMENTS))
        for (x0, y0), (x1, y1) in zip(_WALL_CORNERS, np.roll(_WALL_CORNERS, -1, axis=0), strict=True):
            seg = pymunk.Segment(
                space.static_body,
                (ring * float(x0), ring * float(y0)),
                (ring * float(x1), ring * float(y1)),
                WALL_THICKNESS / 2.0,
            )
            seg.friction = 0.0
            seg.elasticity = 0.0
            space.add(seg)

    @staticmethod
    def _add_capsules(space: pymunk.Space, caps: Capsules) -> None:
        """Static obstacles and non-circular walls: a segment per capsule, a circle per disc."""
        for k in range(len(caps)):
            a = (float(caps.ax[k]), float(caps.ay[k]))
            b = (float(caps.bx[k]), float(caps.by[k]))
            hw = float(caps.hw[k])
            shape: pymunk.Shape
            if a == b:
                shape = pymunk.Circle(space.static_body, hw, offset=a)
            else:
                shape = pymunk.Segment(space.static_body, a, b, hw)
            shape.friction = 0.0
            shape.elasticity = 0.0
            space.add(shape)

    def positions(self, w: int) -> NDArray[np.float64]:
        """(n, 2) positions of world ``w`` in robot order."""
        self._out.clear()
        pb.get_space_bodies(self.spaces[w], self._pos_flags, self._out)
        pos = np.frombuffer(self._out.float_buf(), dtype=np.float64).reshape(self._records, 2)
        return pos[self._slots[w]]

    def step(self, velocities: NDArray[np.float64], active: NDArray[np.bool_], out: NDArray[np.float64]) -> None:
        """Advance active worlds by one 1 s step toward velocities (worlds, n, 2); positions into ``out``.

        Chipmunk integrates positions *before* it solves contacts, so a velocity written straight
        into a body moves it unconstrained for a whole sub-step. The first sub-step does start from
        the commanded velocity (the motion governor has already made it safe, and a robot must not
        coast on last step's velocity); in every sub-step the motor is a force that, with the
        space's damping at 0, sets the velocity to the command during velocity integration, after
        which the contact solver removes whatever would push a body into another or into the wall.
        """
        dt = 1.0 / self.substeps
        cmd = self._cmd
        run = self._run
        if run is not None:
            cmd[:, run] = velocities
        else:
            cmd[self._world_idx, self._slots] = velocities
        self._start[:, :, 0:2] = cmd
        np.multiply(cmd, 1.0 / dt, out=self._start[:, :, 2:4])
        np.multiply(cmd, 1.0 / dt, out=self._force)
        worlds = np.flatnonzero(active)
        self._driver.step(worlds.tolist(), dt, self.substeps, self)
        if len(worlds) == self.worlds and run is not None:
            out[...] = self._pos[:, run]
        elif len(worlds):
            raw = self._pos[worlds]
            out[worlds] = raw[np.arange(len(worlds))[:, None], self._slots[worlds]]


class _PublicDriver:
    """Steps worlds through pymunk's public ``pymunk.batch`` API."""

    def __init__(self, physics: Physics) -> None:
        self.buf = pb.Buffer()
        self.got = pb.Buffer()
        self.start_flags = pb.BodyFields.VELOCITY | pb.BodyFields.FORCE
        self.force_flags = pb.BodyFields.FORCE
        self.pos_flags = pb.BodyFields.POSITION

    def step(self, worlds: list[int], dt: float, substeps: int, ph: Physics) -> None:
        for w in worlds:
            space = ph.spaces[w]
            self.buf.set_float_buf(ph._start[w])
            pb.set_space_bodies(space, self.start_flags, self.buf)
            ph._timed_step(space.step, dt)
            if substeps > 1:
                self.buf.set_float_buf(ph._force[w])
                for _ in range(substeps - 1):
                    pb.set_space_bodies(space, self.force_flags, self.buf)
                    ph._timed_step(space.step, dt)
            self.got.clear()
            pb.get_space_bodies(space, self.pos_flags, self.got)
            ph._pos[w] = np.frombuffer(self.got.float_buf(), dtype=np.float64).reshape(ph._records, 2)


class _DirectDriver:
    """Steps worlds by calling the C functions ``pymunk.batch`` and ``Space.step`` wrap.

    Same functions, same order, same results as :class:`_PublicDriver`, without several Python
    calls per world per sub-step: the per-world float arrays are NumPy memory handed to Chipmunk
    once, at construction. Used when this pymunk exposes those functions (checked at start-up).
    """

    def __init__(self, physics: Physics) -> None:
        from pymunk._chipmunk import ffi, lib

        self.lib = lib
        self.setter = ffi.addressof(lib, "pmSpaceBodySetIteratorFuncBatched")
        self.getter = ffi.addressof(lib, "pmSpaceBodyGetIteratorFuncBatched")
        self.keep: list[Any] = []
        self.ptrs = [sp._space for sp in physics.spaces]
        self.start_data: list[Any] = []
        self.force_data: list[Any] = []
        self.pos_data: list[Any] = []
        self.start_arr: list[Any] = []
        self.force_arr: list[Any] = []
        self.pos_arr: list[Any] = []
        flags = {
            "start": (pb.BodyFields.VELOCITY | pb.BodyFields.FORCE).value,
            "force": pb.BodyFields.FORCE.value,
            "pos": pb.BodyFields.POSITION.value,
        }
        for w in range(physics.worlds):
            for name, array, datas, arrs in (
                ("start", physics._start[w], self.start_data, self.start_arr),
                ("force", physics._force[w], self.force_data, self.force_arr),
                ("pos", physics._pos_store[w], self.pos_data, self.pos_arr),
            ):
                cbuf = ffi.from_buffer("cpFloat[]", array)
                farr = ffi.new("pmFloatArray *")
                farr.arr = cbuf
                farr.max = len(cbuf)
                farr.num = 0
                iarr = lib.pmIntArrayNew(0)
                data = ffi.new("pmBatchedData *")
                data.fields = flags[name]
                data.floatArray = farr
                data.intArray = iarr
                self.keep.extend([cbuf, farr, iarr])
                datas.append(data)
                arrs.append(farr)
        # everything one world's step touches, looked up once rather than per step
        self.per_world = [
            (ptr, self.start_arr[w], self.start_data[w], self.force_arr[w], self.force_data[w],
             self.pos_arr[w], self.pos_data[w])
            for w, ptr in enumerate(self.ptrs)
        ]

    def step(self, worlds: list[int], dt: float, substeps: int, ph: Physics) -> None:
        lib = self.lib
        each, setter, getter, step = lib.cpSpaceEachBody, self.setter, self.getter, lib.cpSpaceStep
        per_world = self.per_world
        more = range(substeps - 1)
        if not ph.timed:
            for w in worlds:
                ptr, start_arr, start_data, force_arr, force_data, pos_arr, pos_data = per_world[w]
                start_arr.num = 0
                each(ptr, setter, start_data)
                step(ptr, dt)
                for _ in more:
                    force_arr.num = 0
                    each(ptr, setter, force_data)
                    step(ptr, dt)
                pos_arr.num = 0
                each(ptr, getter, pos_data)
            return
        clock = time.perf_counter
        floor = 0.0
        for w in worlds:
            ptr, start_arr, start_data, force_arr, force_data, pos_arr, pos_data = per_world[w]
            start_arr.num = 0
            each(ptr, setter, start_data)
            t0 = clock()
            step(ptr, dt)
            floor += clock() - t0
            for _ in more:
                force_arr.num = 0
                each(ptr, setter, force_data)
                t0 = clock()
                step(ptr, dt)
                floor += clock() - t0
            pos_arr.num = 0
            each(ptr, getter, pos_data)
        ph.floor_seconds += floor
