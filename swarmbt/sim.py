"""A batch of independent worlds stepping together, and ``run_scenario``.

:class:`Simulation` owns the columnar state of every world in the batch and runs the step pipeline
(docs/architecture.md): sense, hear, signals, decide, switch, act, broadcast, record. A world's
trajectory depends only on its scenario and seed: every random number is keyed by the world's seed,
physics is one space per world, and finished worlds are frozen, not dropped, so the batch around a
world never changes what happens in it.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import NDArray

from swarmbt.bt.context import Blackboard, KeySpec, Radio, Senses, TickContext
from swarmbt.bt.node import WorldInfo
from swarmbt.bt.runner import EXECUTORS
from swarmbt.errors import ScenarioError, did_you_mean
from swarmbt.kernels import pmath as kernel_math
from swarmbt.pairs import NearPairs
from swarmbt.phases import PhaseMachine
from swarmbt.results import RunReport, RunResult
from swarmbt.scenario.model import Scenario
from swarmbt.world.arena import Arena, Contacts
from swarmbt.world.faults import Faults, FaultState
from swarmbt.world.food import FoodSources, plain_food
from swarmbt.world.layout import pullers_of, source_positions, start_poses
from swarmbt.world.metrics import Metrics
from swarmbt.world.motion import governor, unicycle
from swarmbt.world.neighbours import Neighbours, find_neighbours
from swarmbt.world.occlusion import Occluded, Occlusion
from swarmbt.world.physics import Physics
from swarmbt.world.radio import add_noise, hear
from swarmbt.world.senses import OBSTACLE_GAP, sense
from swarmbt.world.settling import Settling
from swarmbt.world.signals import SignalLayer

if TYPE_CHECKING:
    from swarmbt.bt.spec import TreeSpec
    from swarmbt.scenario.loader import LoadedScenario

MAX_BATCH = 256  # worlds per batch; larger requests run as several batches (results are identical)

Progress = Callable[[int, int], None]
"""``progress(step, cap)``: the current batch has run ``step`` of at most ``cap`` steps."""
StopHook = Callable[[], bool]
"""``stop()``: asked before every step; True stops the run there (:class:`RunInterrupted`)."""
Observer = Callable[["Simulation"], None]
Attach = Callable[["Simulation"], None]  # called with each batch's Simulation before it runs
RunnerFactory = Callable[..., Any]  # (executor, spec, *, rows, tree_name, world) -> TreeRunner


class RunInterrupted(KeyboardInterrupt):
    """A run stopped before its end (Ctrl-C, or a ``stop`` hook); ``results`` are the finished worlds.

    A world has finished when it stopped: its step cap was reached or one of its ``stop`` rules
    held. A stopped world is frozen, so its result is the one an uninterrupted run gives,
    bit for bit; worlds still running are left out. ``results`` are in seed order and ``requested``
    counts every world that was asked for. It is a :class:`KeyboardInterrupt`, so code that does not
    look for it sees the Ctrl-C it always saw.
    """

    def __init__(self, results: Sequence[RunResult], requested: int) -> None:
        super().__init__(f"interrupted: {len(results)} of {requested} worlds had finished")
        self.results = list(results)
        self.requested = requested


def builtin_keys() -> dict[str, KeySpec]:
    """Blackboard keys every robot has, whatever its trees (docs/architecture.md)."""
    return {
        "role": KeySpec(np.int8, 0, "index into swarm.roles", True),
        "puller": KeySpec(np.bool_, False, "has a compass; pulls the sweeper line", True),
        "phase": KeySpec(np.int16, 0, "index of the robot's colony-level phase"),
        "phase_since": KeySpec(np.int32, 0, "step the robot entered its phase"),
        "carrying": KeySpec(np.bool_, False, "holds one food unit"),
        "delivered": KeySpec(np.int32, 0, "food units this robot dropped at the nest"),
        "cmd_x": KeySpec(np.float64, 0.0, "requested velocity ahead, m/step (cleared each step)"),
        "cmd_y": KeySpec(np.float64, 0.0, "requested velocity to the left, m/step (cleared each step)"),
        "force_x": KeySpec(np.float64, 0.0, "virtual force ahead (cleared each step)"),
        "force_y": KeySpec(np.float64, 0.0, "virtual force to the left (cleared each step)"),
    }


@dataclass(eq=False)
class StepState:
    """What the stages of one step hand each other (:meth:`Simulation.step`); made afresh each step.

    ``act`` are the worlds taking the step, ``full`` whether that is every world; ``pos_a`` and
    ``head_a`` their positions and headings. The stages fill in the rest in order: *faults* the
    fault state, message loss and silent radios; *sense* the headings' cosines and sines, the pairs
    (``links``, ``near``), contacts, occlusion, touched sources and senses (of the active worlds);
    *hear* the radio, the senses over every row and the ``working`` rows (active and not dead);
    *decide* the tick context and, for ``stop.quiet_for``, roles and phases before the tick.
    """

    t: int
    active_rows: NDArray[np.bool_]
    act: NDArray[np.intp]
    full: bool
    pos_a: NDArray[np.float64]
    head_a: NDArray[np.float64]
    working: NDArray[np.bool_]
    fs: FaultState | None = None
    message_loss: float = 0.0
    silent: NDArray[np.bool_] | None = None
    cos_all: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    sin_all: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    contacts: Contacts | None = None
    occluded: Occluded | None = None
    links: Neighbours | None = None
    near: NearPairs | None = None
    touch: NDArray[np.bool_] | None = None
    senses: Senses | None = None
    radio: Radio | None = None
    ctx: TickContext | None = None
    role_before: NDArray[np.int8] | None = None
    phase_before: NDArray[np.int16] | None = None


class Simulation:
    """Worlds of one scenario, one per seed, stepping together."""

    def __init__(
        self,
        scenario: Scenario,
        trees: Mapping[str, TreeSpec | None],
        seeds: Sequence[int],
        *,
        executor: str = "batched",
        steps: int | None = None,
        runner_factory: RunnerFactory | None = None,
    ) -> None:
        factory: RunnerFactory
        if runner_factory is None:
            from swarmbt.bt.runner import build_runner

            factory = cast(RunnerFactory, build_runner)
        else:
            factory = runner_factory
        if executor not in EXECUTORS:
            raise ScenarioError(f"unknown executor '{executor}'", hint=did_you_mean(executor, EXECUTORS))
        self.scenario = scenario
        self.executor = executor
        self.cap = steps if steps is not None else scenario.steps
        self.seeds = np.asarray(list(seeds), dtype=np.uint64)
        self.worlds = len(self.seeds)
        self.n = scenario.swarm.robots
        self.rows = self.worlds * self.n
        self.world_of = np.repeat(np.arange(self.worlds, dtype=np.intp), self.n)
        self.local = np.tile(np.arange(self.n, dtype=np.intp), self.worlds)

        sources = source_positions(scenario, self.seeds)
        self.food = sources[:, 0, :]
        """(worlds, 2): the centre of each world's first food source."""
        self.food_sources = None if plain_food(scenario) else FoodSources(scenario, sources, self.n)
        """Every source's units and what became of them; ``None`` for one endless source (then no
        food bookkeeping runs at all)."""
        self.pos, self.heading = start_poses(scenario, self.seeds)
        sw = scenario.swarm
        self.arena: Arena | None = None
        """The obstacles and the non-circular wall (``None`` in a world of only a circular wall)."""
        if scenario.world.obstacles or scenario.world.arena_kind != "circle":
            reach = max((1.0 + OBSTACLE_GAP) * sw.body_radius, sw.body_radius + sw.max_speed)
            self.arena = Arena(scenario.world, reach)
        self.circle_radius: float | None = (
            scenario.world.circle_radius if scenario.world.arena_kind == "circle" else None
        )
        self.physics = Physics(
            self.pos,
            arena_radius=self.circle_radius,
            body_radius=sw.body_radius,
            substeps=sw.substeps,
            capsules=self.arena.caps if self.arena is not None else None,
        )
        self.signals = SignalLayer(scenario)
        self.machine = PhaseMachine.from_scenario(scenario)
        self.world_info = WorldInfo(
            signals=self.signals.kinds(),
            roles=scenario.swarm.roles,
            robots=self.n,
            pullers=scenario.swarm.pullers,
            phases=self.machine.names,
        )
        self.bb = Blackboard(self.rows)
        for key, spec in (builtin_keys() | self.signals.keys()).items():
            self.bb.declare(key, spec)
        self.runners = []
        for tree_name in self.machine.trees:
            runner = factory(
                executor, trees[tree_name], rows=self.rows, tree_name=tree_name, world=self.world_info
            )
            for key, spec in runner.blackboard_keys().items():
                self.bb.declare(key, spec)
            self.runners.append(runner)
        self.signals.use_versions(self.bb)  # floods some tree lowers keep versions (world/signals.py)

        self.bb["phase"][:] = self.machine.initial
        self.bb["role"][:] = scenario.swarm.roles.index(scenario.swarm.initial_role)
        self.bb["puller"][:] = pullers_of(self.local, self.n, scenario.swarm.pullers)
        self.messages: dict[str, np.ndarray] = {}
        self.signals.compose(self.bb, self.messages, self.worlds, self.n)
        self.step_count = 0
        self.active = np.ones(self.worlds, dtype=bool)
        self.end_step = np.zeros(self.worlds, dtype=np.int64)
        self.metrics = Metrics(self.worlds, self.n, self.machine.names, self.machine.initial)
        self.faults = Faults(scenario, self.seeds, self.world_of, self.local) if scenario.faults else None
        """The scenario's faults, or ``None`` without any (then no fault code runs at all)."""
        self.settling = Settling(self.signals, self.worlds, self.n) if scenario.faults else None
        """How long each gradient takes to settle after robots fail (with faults only)."""
        self.occlusion = Occlusion.of_world(scenario.world, sw.comm_range) if sw.occlusion else None
        """The obstacles and walls that block radio links (``swarm.occlusion``), or ``None``."""
        self.stop_rules = scenario.stop.rules()
        self.stopped_by = np.full(self.worlds, "", dtype=object)
        """Per world: the stop rule that stopped it, ``steps`` for the cap ("" while it runs)."""
        self.quiet_since = np.zeros(self.worlds, dtype=np.int64)
        """Per world: the last step a robot changed role or phase (with ``stop.quiet_for`` only)."""
        # pairs this close are what proximity sensing and the motion governor look at
        self.near_range = 3.5 * scenario.swarm.body_radius + 2.0 * scenario.swarm.max_speed
        self.last_ctx: TickContext | None = None
        self._full_senses: Senses | None = None
        # (headings, their cosines, their sines) of the last step, reused while the headings stand
        self._heading_cos_sin: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]] | None = None
        self._observers: list[Observer] = []
        self._decided: list[Observer] = []

    def observe(self, observer: Observer) -> None:
        """Call ``observer(self)`` now, and again at the end of every step.

        For recorders (``run --series``) that look at the state between steps. An observer must
        only read: it sees the live blackboard and arrays, and whatever it changed would change the
        run. Observers run after the step's record stage, so ``step_count``, ``end_step`` and
        ``active`` already say which worlds took the step and which stopped at it.
        """
        self._observers.append(observer)
        observer(self)

    def observe_decisions(self, observer: Observer) -> None:
        """Call ``observer(self)`` after the decide stage of every step, before the switch stage.

        For recorders that show a tick as it happened (``swarmbt trace``): the trees' node statuses
        are the ones this tick left, before a robot that switches phase halts its tree, and
        ``last_ctx.radio`` still holds what the robots heard this step (the broadcast stage later
        replaces the messages). As for :meth:`observe`, the observer must only read.
        """
        self._decided.append(observer)

    # -- the step pipeline ---------------------------------------------------------------------

    def step(self) -> None:
        """Advance every active world by one step (1 s of robot time): the stages of
        docs/architecture.md "One step", in order, each handing the next what it found in a
        :class:`StepState`."""
        s = self._stage_start()
        self._stage_faults(s)
        self._stage_sense(s)
        self._stage_hear(s)
        self._stage_signals(s)
        self._stage_decide(s)
        self._stage_switch(s)
        self._stage_act(s)
        self._stage_broadcast(s)
        self._stage_record(s)

    def _stage_start(self) -> StepState:
        """Which worlds take this step: stages up to *hear* look at the active worlds only (a
        stopped world costs nothing); the rest work on every row, masked."""
        t = self.step_count + 1
        active_rows = self.active[self.world_of]
        act = np.flatnonzero(self.active)
        full = len(act) == self.worlds
        return StepState(t=t, active_rows=active_rows, act=act, full=full,
                         pos_a=self.pos if full else self.pos[act],
                         head_a=self.heading if full else self.heading[act], working=active_rows)

    def _stage_faults(self, s: StepState) -> None:
        """0. faults: what fails at this step (decided outside the robots, never read by them), and
        the message loss and silent radios the *hear* stage applies."""
        sw = self.scenario.swarm
        fs = self.faults.step(s.t, self.bb["role"], s.active_rows) if self.faults is not None else None
        s.fs = fs
        s.message_loss = sw.message_loss if fs is None else fs.message_loss(sw.message_loss)
        if fs is not None and fs.silent is not None:
            s.silent = fs.silent if s.full else self._subset(fs.silent, s.act)

    def _stage_sense(self, s: StepState) -> None:
        """1. sense: the headings' cosines and sines, the pairs within radio (or near) range, the
        robots near an obstacle or a wall, and every robot's senses, for the active worlds."""
        sw = self.scenario.swarm
        cached = self._heading_cos_sin
        if cached is not None and cached[0] is self.heading:
            s.cos_all, s.sin_all = cached[1], cached[2]
        else:
            s.sin_all, s.cos_all = kernel_math.sincos(self.heading)
        cos_sin = (s.cos_all, s.sin_all) if s.full else (s.cos_all[s.act], s.sin_all[s.act])
        pos_a, act = s.pos_a, s.act
        # robots near an obstacle or a non-circular wall: found once, for the senses and the governor
        s.contacts = self.arena.contacts(pos_a) if self.arena is not None else None
        s.occluded = None if self.occlusion is None else self.occlusion.at(pos_a)
        # who is near whom: the pairs within radio range (or the near range, if wider), found once
        s.links = find_neighbours(pos_a, max(sw.comm_range, self.near_range))
        s.near = s.links.near_pairs(self.near_range)
        s.touch = self._touching(pos_a, s.t, act)
        puller = self.bb["puller"].reshape(self.worlds, self.n)
        s.senses = sense(self.scenario, pos_a, s.head_a, cos_sin, self.food[act], s.near, puller[act], s.contacts,
                         None if s.touch is None else np.asarray(s.touch.any(axis=2)))

    def _stage_hear(self, s: StepState) -> None:
        """2. hear: the links heard this step (range, occlusion, silent radios, message loss) with
        the messages of the last broadcast; then the senses and radio placed among every row of the
        batch, with the faults of the step on them; and the food the world sees touched."""
        sw = self.scenario.swarm
        act, full = s.act, s.full
        assert s.links is not None and s.senses is not None
        radio: Radio = hear(
            s.links, comm_range=sw.comm_range, message_loss=s.message_loss, seeds=self.seeds[act], step=s.t,
            messages=self.messages, world_of=self.world_of, cos=s.cos_all, sin=s.sin_all,
            into=None if full else (act, self.worlds), silent=s.silent, occluded=s.occluded,
        )
        senses = s.senses if full else self._scatter_senses(act, s.senses)
        fs = s.fs
        if fs is not None:
            senses, radio = self._faulty(fs, senses, radio, s.t, s.cos_all, s.sin_all)
            if fs.dead is not None:
                s.working = s.active_rows & ~fs.dead  # a dead robot's blackboard stands still
        s.senses, s.radio = senses, radio
        self.metrics.observe_food(s.t, senses.at_food, self.bb["phase"], self.active)
        if self.food_sources is not None and s.touch is not None:
            self._observe_sources(s.t, s.touch, act, senses.at_food)

    def _stage_signals(self, s: StepState) -> None:
        """3. signals: every gradient and flood key recomputed from what each working robot heard
        (and, with faults, how long each gradient takes to settle)."""
        assert s.senses is not None and s.radio is not None
        self.signals.update(self.bb, s.senses, s.radio, s.working)
        if self.settling is not None and self.faults is not None:
            self.settling.observe(s.t, self.bb, self.faults.newly_struck, s.fs, s.active_rows)

    def _stage_decide(self, s: StepState) -> None:
        """4. decide: motion commands cleared, each working robot's phase tree ticked once, the food
        units robots reached for handed out; then the decision observers."""
        sw = self.scenario.swarm
        assert s.senses is not None and s.radio is not None
        for key in ("cmd_x", "cmd_y", "force_x", "force_y"):
            if s.full:
                self.bb[key].fill(0.0)
            else:
                self.bb[key][s.active_rows] = 0.0
        ctx = TickContext(
            step=s.t, n=self.n, seeds=self.seeds, world_of=self.world_of, local=self.local, bb=self.bb,
            senses=s.senses, radio=s.radio, hardware=sw, roles=sw.roles, signals=self.world_info.signals,
        )
        s.ctx = ctx
        self.last_ctx = ctx
        phase = self.bb["phase"]
        if "quiet_for" in self.stop_rules:
            s.role_before, s.phase_before = self.bb["role"].copy(), phase.copy()
        if self.food_sources is not None:
            carrying_before, delivered_before = self.bb["carrying"].copy(), self.bb["delivered"].copy()
        for p, runner in enumerate(self.runners):
            rows = np.flatnonzero(s.working & (phase == p))
            if len(rows):
                runner.tick(ctx, rows)
        if self.food_sources is not None:  # the world hands out the units the robots reached for
            self.food_sources.settle(self.bb["carrying"], carrying_before, self.bb["delivered"], delivered_before)
        for observer in self._decided:
            observer(self)

    def _stage_switch(self, s: StepState) -> None:
        """5. switch: each working robot checks its phase's switch rules against its own blackboard."""
        assert s.ctx is not None
        self._switch(s.ctx, np.flatnonzero(s.working), s.t)

    def _stage_act(self, s: StepState) -> None:
        """6. act: motion commands become a bounded turn and a forward speed, capped by the
        proximity reflex (the governor), and pymunk steps the bodies."""
        sw = self.scenario.swarm
        fs, act, full = s.fs, s.act, s.full
        heading, speed = unicycle(self.bb["cmd_x"], self.bb["cmd_y"], self.heading.reshape(-1),
                                  max_speed=sw.max_speed, max_turn=sw.max_turn)
        if fs is not None and fs.stuck is not None:  # wheels that do not turn: no move, no turn
            heading = np.where(fs.stuck, self.heading.reshape(-1), heading)
            speed = np.where(fs.stuck, 0.0, speed)
        if full:
            self.heading = heading.reshape(self.worlds, self.n)
        else:
            self.heading = np.where(s.active_rows, heading, self.heading.reshape(-1)).reshape(self.worlds, self.n)
        speed = speed.reshape(self.worlds, self.n)
        # one sincos of the new headings a step: for the governor, the velocities, and (the headings
        # being unchanged until then) the next step's senses
        sin_h, cos_h = kernel_math.sincos(self.heading)
        self._heading_cos_sin = (self.heading, cos_h, sin_h)
        limits = {"body_radius": sw.body_radius, "max_speed": sw.max_speed}
        wall = self.circle_radius
        assert s.near is not None
        if full:
            speed = governor(speed, (cos_h, sin_h), s.pos_a, s.near, arena_radius=wall, contacts=s.contacts, **limits)
        else:
            speed[act] = governor(speed[act], (cos_h[act], sin_h[act]), s.pos_a, s.near, arena_radius=wall,
                                  contacts=s.contacts, **limits)
        vel = np.stack([speed * cos_h, speed * sin_h], axis=2)
        self.physics.step(vel, self.active, self.pos)

    def _stage_broadcast(self, s: StepState) -> None:
        """7. broadcast: each robot's outgoing message composed from its blackboard."""
        self.signals.compose(self.bb, self.messages, self.worlds, self.n)

    def _stage_record(self, s: StepState) -> None:
        """8. record: the step counted, contacts and quiet spells observed from the global view
        (never read by robots), the stop rules applied to the worlds they stop; then the observers."""
        t = s.t
        radio = s.radio
        assert radio is not None
        self.step_count = t
        self.end_step[self.active] = t
        self.metrics.contacts.observe(t, lambda: radio.neighbourhood.links, self.bb["phase"], s.working,
                                      self.active)
        if s.role_before is not None and s.phase_before is not None:
            changed = (self.bb["role"] != s.role_before) | (self.bb["phase"] != s.phase_before)
            self.quiet_since[changed.reshape(self.worlds, self.n).any(axis=1) & self.active] = t
        for rule in self.stop_rules:
            hit = self.active & self._stop_rule_holds(rule, t)
            self.stopped_by[hit] = rule
            self.active &= ~hit
        if t >= self.cap:
            self.stopped_by[self.active] = "steps"
            self.active[:] = False
        for observer in self._observers:
            observer(self)

    def _stop_rule_holds(self, rule: str, t: int) -> NDArray[np.bool_]:
        """Per world: whether stop rule ``rule`` (:meth:`StopSpec.rules`) holds after step ``t``."""
        stop = self.scenario.stop
        if rule == "after_found":
            assert stop.after_found is not None
            found = self.metrics.time_found >= 0
            return found & (t >= self.metrics.time_found + stop.after_found)
        if rule == "returned":
            assert stop.returned is not None
            return np.asarray(self.bb["delivered"].reshape(self.worlds, self.n).sum(axis=1) >= stop.returned)
        if rule == "food_gone":
            if self.food_sources is None:  # one endless source (refused when the scenario loads)
                return np.zeros(self.worlds, dtype=bool)
            return self.food_sources.gone()
        if rule == "quiet_for":
            assert stop.quiet_for is not None
            return np.asarray(t - self.quiet_since >= stop.quiet_for)
        raise ValueError(f"unknown stop rule {rule!r}")

    def _touching(self, pos_a: NDArray[np.float64], t: int, act: NDArray[np.intp]) -> NDArray[np.bool_] | None:
        """(active worlds, n, sources): who touches which food source that is there, or ``None``
        with one endless source (the senses then test it as they always have)."""
        if self.food_sources is None:
            return None
        return self.food_sources.touching(pos_a, t, act)

    def _observe_sources(self, t: int, touch: NDArray[np.bool_], act: NDArray[np.intp],
                         at_food: NDArray[np.bool_]) -> None:
        """Keep who touches which source this step (full batch; a blind robot touches nothing)."""
        assert self.food_sources is not None
        full = np.zeros((self.worlds, self.n, self.food_sources.count), dtype=bool)
        full[act] = touch
        full &= at_food.reshape(self.worlds, self.n)[:, :, None]
        self.food_sources.observe(t, full, self.active)

    def _subset(self, mask: NDArray[np.bool_], act: NDArray[np.intp]) -> NDArray[np.bool_]:
        """The rows of the active worlds ``act`` of a per-row ``mask``, in order."""
        return mask.reshape(self.worlds, self.n)[act].reshape(-1)

    def _faulty(
        self, fs: FaultState, senses: Senses, radio: Radio, t: int, cos: NDArray[np.float64],
        sin: NDArray[np.float64],
    ) -> tuple[Senses, Radio]:
        """The senses and radio robots get this step under faults: blind robots' proximity senses
        read False, and heard ranges and bearings carry the noise of the step."""
        if fs.blind is not None:
            seeing = ~fs.blind
            senses = Senses(senses.at_nest & seeing, senses.at_food & seeing, senses.obstacle_ahead & seeing,
                            senses.compass)
        if fs.noise is not None:
            radio = add_noise(radio, range_sd=fs.noise[0], bearing_sd=fs.noise[1], seeds=self.seeds, step=t,
                              cos=cos, sin=sin)
        return senses, radio

    def _scatter_senses(self, act: NDArray[np.intp], senses: Senses) -> Senses:
        """Senses of the active worlds, placed in full-batch arrays at their own rows.

        Rows of stopped worlds keep stale values; no tree ticks them and no signal is written for
        them, so nothing reads them.
        """
        if self._full_senses is None:
            z = np.zeros(self.rows, dtype=bool)
            self._full_senses = Senses(z.copy(), z.copy(), z.copy(), np.full(self.rows, np.nan))
        rows = (act[:, None] * self.n + np.arange(self.n)[None, :]).reshape(-1)
        fs = self._full_senses
        for name in ("at_nest", "at_food", "obstacle_ahead", "compass"):
            getattr(fs, name)[rows] = getattr(senses, name)
        return fs

    def _switch(self, ctx: TickContext, rows: NDArray[np.intp], t: int) -> None:
        if len(rows) == 0:
            return
        old = self.bb["phase"][rows]
        new = self.machine.switches(self.bb, rows, t)
        moved = new != old
        if not moved.any():
            return
        moved_rows, moved_old, moved_new = rows[moved], old[moved], new[moved]
        for p in np.unique(moved_old):
            self.runners[int(p)].halt(ctx, moved_rows[moved_old == p])
        self.bb["phase"][moved_rows] = moved_new
        self.bb["phase_since"][moved_rows] = t
        self.metrics.observe_switch(t, moved_rows, moved_old, moved_new, ctx.radio.links)

    @property
    def done(self) -> bool:
        return not self.active.any()

    def run(
        self, progress: Progress | None = None, *, every: int = 1, stop: StopHook | None = None
    ) -> list[RunResult]:
        """Step until every world has stopped; one result per world, in seed order.

        ``progress(step, cap)`` is called once before the first step, after every ``every``-th step
        and after the last one; a display asks for ``every`` > 1 so that it costs nothing next to the
        steps. ``stop()`` is asked before each step and, when it answers True, the run ends there
        with :class:`RunInterrupted`; so does a Ctrl-C that lands inside a step (only the worlds
        that had stopped are reported, and a stopped world is not touched by a step). Neither hook
        changes what the worlds do.
        """
        if every < 1:
            raise ValueError(f"every must be at least 1, got {every}")
        if progress is not None:
            progress(self.step_count, self.cap)
        try:
            while not self.done:
                if stop is not None and stop():
                    raise RunInterrupted(self.finished(), self.worlds)
                self.step()
                if progress is not None and (self.step_count % every == 0 or self.done):
                    progress(self.step_count, self.cap)
        except RunInterrupted:
            raise
        except KeyboardInterrupt as exc:
            raise RunInterrupted(self.finished(), self.worlds) from exc
        return self.results()

    def finished(self) -> list[RunResult]:
        """The results of the worlds that have stopped so far, in seed order (all of them once done)."""
        return self.results([w for w in range(self.worlds) if not self.active[w]])

    # -- results -------------------------------------------------------------------------------

    def digest(self, w: int) -> str:
        """Hex digest of world ``w``'s state: positions, headings and every blackboard column."""
        h = hashlib.sha256()
        h.update(np.ascontiguousarray(self.pos[w]).tobytes())
        h.update(np.ascontiguousarray(self.heading[w]).tobytes())
        rows = slice(w * self.n, (w + 1) * self.n)
        for key in sorted(self.bb):
            col = self.bb[key][rows]
            h.update(key.encode())
            h.update(str(col.dtype).encode())
            h.update(np.ascontiguousarray(col).tobytes())
        h.update(str(int(self.end_step[w])).encode())
        return h.hexdigest()

    def results(self, worlds: Sequence[int] | None = None) -> list[RunResult]:
        """The result of each of ``worlds`` (default: every world), as things stand now."""
        out = []
        delivered = self.bb["delivered"].reshape(self.worlds, self.n).sum(axis=1)
        phase = self.bb["phase"]
        for w in range(self.worlds) if worlds is None else worlds:
            tf = int(self.metrics.time_found[w])
            found = tf >= 0
            end = int(self.end_step[w])
            rate = None
            if found:
                rate = float(delivered[w]) / (end - tf) if end > tf else 0.0
            fp = int(self.metrics.found_phase[w])
            out.append(
                RunResult(
                    seed=int(self.seeds[w]),
                    found=found,
                    time_found=tf if found else None,
                    returned=int(delivered[w]),
                    return_rate=rate,
                    found_in_phase=self.machine.names[fp] if fp >= 0 else None,
                    phases={k: v.to_json() for k, v in self.metrics.phase_stats(w).items()},
                    state_digest=self.digest(w),
                    steps_run=end,
                    switches=[s.to_json() for s in self.metrics.switch_stats(w, phase[w * self.n : (w + 1) * self.n])],
                    faults=self.faults.struck(w) if self.faults is not None else [],
                    settling=self.settling.events(w) if self.settling is not None else [],
                    phase_changes=self.metrics.phase_changes(w),
                    stopped_by=str(self.stopped_by[w]) or None,
                    food=self._food_results(w, tf, int(delivered[w])),
                )
            )
        return out

    def _food_results(self, w: int, time_found: int, delivered: int) -> list[dict[str, Any]]:
        """World ``w``'s ``food`` entries: per source, when it was found, the units returned from
        it and the units left (``None`` for an endless source)."""
        if self.food_sources is not None:
            return self.food_sources.results(w)
        return [{"source": 0, "found": time_found if time_found >= 0 else None, "returned": delivered,
                 "units_left": None}]

    def world_view(self, w: int) -> dict[str, Any]:
        """Everything about world ``w`` a picture needs (global view; never given to robots).

        ``food`` is the first source's centre; ``food_sources`` (sources, 2) every source's.
        """
        rows = slice(w * self.n, (w + 1) * self.n)
        return {
            "positions": self.pos[w].copy(),
            "headings": self.heading[w].copy(),
            "food": self.food[w].copy(),
            "food_sources": (self.food[w][None, :] if self.food_sources is None
                             else self.food_sources.positions[w]).copy(),
            "blackboard": {k: self.bb[k][rows].copy() for k in self.bb},
            "step": self.step_count,
            "phases": self.machine.names,
            "roles": self.scenario.swarm.roles,
        }


def run_seeds(
    scenario: Scenario,
    trees: Mapping[str, TreeSpec],
    seeds: Sequence[int],
    *,
    executor: str = "batched",
    steps: int | None = None,
    progress: Progress | None = None,
    every: int = 1,
    stop: StopHook | None = None,
    attach: Attach | None = None,
) -> list[RunResult]:
    """Run one world per seed, in batches of at most ``MAX_BATCH`` worlds.

    ``progress``, ``every`` and ``stop`` are :meth:`Simulation.run`'s, for each batch in turn
    (``progress`` counts each batch's steps from 0). When the run is stopped, the
    :class:`RunInterrupted` raised carries every world of the batches that had ended, followed
    by the stopped worlds of the batch that was running. ``attach`` is called with each batch's
    :class:`Simulation` before it steps, to add observers (:meth:`Simulation.observe`); a run
    with observers gives the same results as one without.
    """
    seeds = list(seeds)
    out: list[RunResult] = []
    try:
        for start in range(0, len(seeds), MAX_BATCH):
            if stop is not None and stop():
                raise RunInterrupted([], len(seeds))
            chunk = seeds[start : start + MAX_BATCH]
            sim = Simulation(scenario, trees, chunk, executor=executor, steps=steps)
            if attach is not None:
                attach(sim)
            out.extend(sim.run(progress, every=every, stop=stop))
    except RunInterrupted as exc:
        raise RunInterrupted(out + exc.results, len(seeds)) from exc
    except KeyboardInterrupt as exc:  # between batches, or while one is built
        raise RunInterrupted(out, len(seeds)) from exc
    return out


def run_scenario(
    scenario: LoadedScenario,
    *,
    seed: int | None = None,
    runs: int = 1,
    steps: int | None = None,
    executor: str = "batched",
    progress: Progress | None = None,
    every: int = 1,
    stop: StopHook | None = None,
    attach: Attach | None = None,
) -> RunReport:
    """Run ``runs`` worlds of a loaded scenario with seeds ``seed … seed + runs - 1``.

    ``progress``, ``every``, ``stop`` and ``attach`` are :func:`run_seeds`'s; a stopped run
    raises :class:`RunInterrupted` with the worlds that had finished.
    """
    first = scenario.model.seed if seed is None else seed
    results = run_seeds(scenario.model, scenario.trees, range(first, first + runs), executor=executor,
                        steps=steps, progress=progress, every=every, stop=stop, attach=attach)
    return RunReport(scenario=scenario.model.name, runs=results, executor=executor, identity=scenario.identity())
