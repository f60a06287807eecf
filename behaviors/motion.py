"""Motion: standing still, random walk, following a gradient, and moving along the virtual force.

Nodes ask for motion by writing ``cmd_x``/``cmd_y``: a velocity in the robot's own frame (x ahead,
y to the left), metres per step, cleared before every decide step. The world's motion model
(``swarmbt.world.motion``) turns the robot toward that direction by at most ``max_turn`` and then
drives forward at the requested speed (capped at ``max_speed``), scaled by how well the robot now
faces the direction; a direction behind the robot makes it turn on the spot. The nodes here rely on
exactly that: a direction within ``max_turn`` of straight ahead is turned in one step at full
speed, and a direction straight behind is a turn on the spot.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from swarmbt.kernels import along_force, heard_rows, pmath, wander
from swarmbt.nodes import (
    GradientRef,
    IndexArray,
    KeySpec,
    Node,
    NodeParams,
    TickContext,
    constant,
    read_rows,
    register,
    status,
    write_rows,
)

from ._util import SPIN_SPEC, steer_clear

HALF_PI = np.float64(np.pi / 2)

FOLLOW_SPIN = "follow_gradient.spin"
RANDOM_WALK_TURN = "random_walk.turn"
RANDOM_WALK_TURN_SPEC = KeySpec(
    np.float64, 0.0, "radians the random walker still means to turn (positive: to the left)"
)


@register
class HoldPosition(Node):
    """Stand still this step (zero motion command); always SUCCESS.

    SUCCESS rather than RUNNING because motion commands are cleared before every step: holding is
    complete for this step once the command is zero, and a SUCCESS lets ``hold_position`` end a
    sequence without latching a composite that remembers its running child (a beacon's branch is
    then re-checked every tick).
    """

    name = "hold_position"
    kind = "action"

    class Params(NodeParams):
        pass

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        ctx.set_motion(idx, 0.0, 0.0)
        return constant(status.SUCCESS, len(idx))


@register
class RandomWalk(Node):
    """Wander: drive straight, now and then turn by a random angle, turn away from obstacles; RUNNING.

    Each tick, with probability ``turn_chance``, the robot picks a new turn, uniform in
    [-max_angle, max_angle]; it turns at most the hardware's ``max_turn`` per step while driving on,
    remembering the rest in the ``random_walk.turn`` key. When its obstacle sensor fires it turns on
    the spot by at least a quarter turn (continuing a turn it had started, else to a random side)
    until the way ahead is clear. All of it is relative to the robot's own heading (no compass).
    """

    name = "random_walk"
    kind = "action"

    class Params(NodeParams):
        speed: float = Field(default=1.0, gt=0.0, le=1.0, description="forward speed, fraction of max_speed")
        turn_chance: float = Field(
            default=0.1, ge=0.0, le=1.0, description="probability per tick of picking a new random turn"
        )
        max_angle: float = Field(
            default=float(np.pi), gt=0.0, le=float(np.pi), description="largest new random turn, radians"
        )

    params: Params

    def blackboard_keys(self) -> dict[str, KeySpec]:
        return {RANDOM_WALK_TURN: RANDOM_WALK_TURN_SPEC}

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        p = self.params
        memory = ctx.bb[RANDOM_WALK_TURN]
        u_new, u_angle = ctx.uniforms(self.stream, idx, (0, 1))
        blocked = read_rows(ctx.senses.obstacle_ahead, idx)
        u_side = u_new  # read only where blocked: a robot's draw is the same whoever else draws
        hit = np.flatnonzero(blocked)
        if len(hit):
            u_side = u_new.copy()
            u_side[hit] = ctx.uniform(self.stream, idx[hit], 2)
        v = np.float64(p.speed) * np.float64(ctx.hardware.max_speed)
        left, vx, vy = wander.random_walk(
            read_rows(memory, idx), u_new, u_angle, blocked, u_side, p.turn_chance, p.max_angle,
            ctx.hardware.max_turn, v,
        )
        write_rows(memory, idx, left)
        ctx.set_motion(idx, vx, vy)
        return constant(status.RUNNING, len(idx))


@register
class FollowGradient(Node):
    """Head down gradient ``signal``: toward the nearest heard neighbour holding the least non-zero value.

    RUNNING while the robot hears some non-zero value; FAILURE (no motion written) when it hears
    none, so a selector can fall back to a random walk. When the target neighbour is closer than
    ``pass_distance`` body radii, the robot veers to pass it on the side it already lies on --
    straight at the neighbour at that distance, tangentially at contact -- so a walker keeps moving
    down the gradient instead of pushing against a beacon. It never drives toward a body it touches
    (the world would stop it there for good): it takes the nearest direction that is clear this
    step, or turns on the spot, always the same way, until one is (``follow_gradient.spin``). A
    robot whose own value is 1 is itself a source (it touches the nest or food the gradient leads
    to): it has arrived, so it stands still and the node returns SUCCESS.
    """

    name = "follow_gradient"
    kind = "action"
    primary = "signal"

    class Params(NodeParams):
        signal: GradientRef = Field(description="a gradient declared under signals: (e.g. nest_gradient)")
        speed: float = Field(default=1.0, gt=0.0, le=1.0, description="forward speed, fraction of max_speed")
        pass_distance: float = Field(
            default=3.0, ge=0.0, description="within this many body radii of the target, veer to pass it"
        )

    params: Params

    def blackboard_keys(self) -> dict[str, KeySpec]:
        return {FOLLOW_SPIN: SPIN_SPEC}

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        p = self.params
        heard = ctx.heard(idx)
        _, target = heard.least_nonzero(p.signal)  # the nearest of those heard with the least non-zero value
        hears = target >= 0
        arrived = read_rows(ctx.bb[p.signal], idx) == 1
        move = hears > arrived  # hears a value and has not arrived
        spin = ctx.bb[FOLLOW_SPIN]
        spin[idx[~move]] = 0
        mv = np.flatnonzero(move)
        if len(mv):
            rows = idx if len(mv) == len(idx) else idx[mv]
            bearing = heard.pick(target[mv], "bearing")
            side = np.where(bearing >= 0, -1.0, 1.0)
            frac = _veer(heard.pick(target[mv], "range"), p.pass_distance, ctx.hardware.body_radius)
            want = bearing + side * frac * HALF_PI
            heading = steer_clear(ctx, heard if rows is idx else ctx.heard(rows), want, side, spin)
            v = np.float64(p.speed) * np.float64(ctx.hardware.max_speed)
            sin, cos = pmath.sincos(heading)
            ctx.set_motion(rows, v * cos, v * sin)
        out = np.add(hears, status.FAILURE, dtype=np.int8)  # RUNNING if it hears a value, else FAILURE
        if arrived.any():
            ctx.set_motion(idx[arrived], 0.0, 0.0)
            out[arrived] = status.SUCCESS
        return out


def _veer(dist: np.ndarray, pass_distance: float, body_radius: float) -> np.ndarray:
    """How far a walker at range ``dist`` of its target veers off it, in quarter turns: 0 from
    ``pass_distance`` body radii on, rising linearly to 1 at contact (two body radii)."""
    body = np.float64(body_radius)
    d_pass = np.float64(pass_distance) * body
    span = d_pass - 2.0 * body  # from the pass distance down to contact
    frac = np.minimum((d_pass - dist) / span, 1.0) if span > 0 else np.ones(len(dist))
    return np.where(dist < d_pass, frac, 0.0)


@register
class MoveAlongForce(Node):
    """Move in the direction of the summed virtual force, at a speed proportional to it; RUNNING.

    The command is ``gain`` times the force in ``force_x``/``force_y`` (the world caps the speed at
    max_speed). Forces weaker than ``deadband`` give no motion, which stops a settled formation from
    jittering. With ``hold_at_nest`` robots touching the nest stand still -- the paper's "two robots
    directly next to the nest never move", which anchors the sweeper's line at the nest. Pullers are
    never held: a puller pinned at the nest would pin the tip of the line to its root. With
    ``nest_signal`` a robot at the nest holds only while it hears few others there, and with
    ``nest_leave_chance`` a small group leaves one robot at a time (:func:`_holds_at_nest`).
    """

    name = "move_along_force"
    kind = "action"

    class Params(NodeParams):
        gain: float = Field(default=0.05, gt=0.0, description="metres per step per unit of virtual force")
        hold_at_nest: bool = Field(
            default=True, description="robots touching the nest (not pullers) stand still"
        )
        deadband: float = Field(default=0.0, ge=0.0, description="forces weaker than this give no motion")
        nest_signal: GradientRef | None = Field(
            default=None,
            description="gradient whose value 1 marks robots at the nest; hold only if few are heard",
        )
        nest_crowd: int = Field(
            default=1, ge=0, description="with nest_signal: most other robots at the nest heard while holding"
        )
        nest_leave_chance: float = Field(
            default=1.0,
            gt=0.0,
            le=1.0,
            description="with nest_signal: chance a step that a robot of a crowd of nest_crowd + 2 moves on",
        )
        leave_by_coin: bool = Field(
            default=True, description="false: ignore nest_leave_chance (the whole crowd moves on, docs/ablation.md)"
        )

    params: Params

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        p = self.params
        crowd, coin, use_coin = _nest_crowd(ctx, idx, p, self.stream)
        vx, vy = along_force.along_force(
            read_rows(ctx.bb["force_x"], idx), read_rows(ctx.bb["force_y"], idx), read_rows(ctx.senses.at_nest, idx),
            read_rows(ctx.bb["puller"], idx), crowd, coin, p.gain, p.deadband, p.hold_at_nest, p.nest_crowd,
            p.nest_leave_chance, use_coin,
        )
        ctx.set_motion(idx, vx, vy)
        return constant(status.RUNNING, len(idx))


def _nest_crowd(
    ctx: TickContext, idx: IndexArray, p: MoveAlongForce.Params, stream: int
) -> tuple[np.ndarray, np.ndarray, bool]:
    """What ``move_along_force``'s rule for holding at the nest reads, per robot of ``idx``:
    the crowd at the nest it hears (−1: not counted) and its coin, and whether coins count.

    The rule (:mod:`swarmbt.kernels.along_force`): a robot touching the nest holds unless it is a
    puller. With ``nest_signal`` (the nest gradient)
    it holds only while it hears at most ``nest_crowd`` other robots at the nest (those broadcasting
    1 for that gradient): a crowd at the nest, as at the start of a run, spreads out under the
    forces like everyone else until only the anchors remain, instead of freezing and walling the
    pullers in.

    With ``nest_leave_chance`` below 1, a group at the nest one larger than ``nest_crowd`` allows
    leaves one robot at a time: each of its robots moves on with that chance a step and holds
    otherwise. Counted alone, three robots at the nest each hear two others and all leave in the
    same step, and the line loses its anchor (a beacon field with three beacons on the nest when the
    colony switches to the sweeper then drifts off the nest, pullers first, until it lies against
    the wall and never turns). With the coin flip -- the paper's own device against beacons that
    would all leave at once -- the first robot to step off the nest leaves the other two hearing one
    each, and they hold. A larger crowd (the start cluster) spreads as before, every robot moving:
    holding anyone there pins the line while it unravels.
    """
    if not p.hold_at_nest or p.nest_signal is None:
        none = np.full(len(idx), -1, dtype=np.int64)
        return none, np.zeros(len(idx)), False
    indptr, values = ctx.heard_values(p.nest_signal)
    crowd = heard_rows.count_heard(indptr, values, idx, 1)
    use_coin = p.nest_leave_chance < 1.0 and p.leave_by_coin
    # a robot's coin depends on (world, step, stream, robot) only: drawn for every robot, it is the
    # coin it would get drawn alone
    coin = ctx.uniform(stream, idx) if use_coin else np.zeros(len(idx))
    return crowd, coin, use_coin
