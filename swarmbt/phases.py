"""Colony-level state machine: each robot's phase and the switch rules that move it on.

Every robot holds its own ``phase`` key and checks its phase's rules against its own blackboard
after its tree has ticked; the first rule that holds moves it. There is no leader and no global
view: the colony switches together only because the signal a rule watches reaches every robot at
nearly the same time (the paper, section 3.3).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from swarmbt.bt.context import Blackboard
from swarmbt.scenario.model import Condition, Scenario

Test = Callable[[Blackboard, NDArray[np.intp], int], NDArray[np.bool_]]


def compile_condition(cond: Condition) -> Test:
    """A vectorised test ``(bb, rows, step) -> bool per row`` for one switch condition."""
    if cond.signal is not None:
        s = cond.signal
        if cond.zero_for is not None:
            k = cond.zero_for
            return lambda bb, rows, step: bb[f"{s}.zero_for"][rows] >= k
        if cond.nonzero_for is not None:
            k = cond.nonzero_for
            return lambda bb, rows, step: bb[f"{s}.nonzero_for"][rows] >= k
        if cond.above is not None:
            v = cond.above
            return lambda bb, rows, step: bb[s][rows] > v
        below = cond.below
        assert below is not None
        return lambda bb, rows, step: bb[s][rows] < below
    if cond.flood is not None:
        f = cond.flood
        return lambda bb, rows, step: bb[f][rows].astype(bool)
    if cond.in_phase_for is not None:
        k = cond.in_phase_for
        return lambda bb, rows, step: (step - bb["phase_since"][rows]) >= k
    if cond.all_ is not None:
        parts = [compile_condition(c) for c in cond.all_]

        def all_of(bb: Blackboard, rows: NDArray[np.intp], step: int) -> NDArray[np.bool_]:
            out = np.ones(len(rows), dtype=bool)
            for p in parts:
                out &= p(bb, rows, step)
            return out

        return all_of
    if cond.any_ is not None:
        parts = [compile_condition(c) for c in cond.any_]

        def any_of(bb: Blackboard, rows: NDArray[np.intp], step: int) -> NDArray[np.bool_]:
            out = np.zeros(len(rows), dtype=bool)
            for p in parts:
                out |= p(bb, rows, step)
            return out

        return any_of
    assert cond.not_ is not None
    inner = compile_condition(cond.not_)
    return lambda bb, rows, step: ~inner(bb, rows, step)


@dataclass(frozen=True)
class Rule:
    target: int
    test: Test


@dataclass(frozen=True)
class PhaseMachine:
    """Phase names (index = value of the ``phase`` key), the initial phase, each phase's tree and rules."""

    names: tuple[str, ...]
    initial: int
    trees: tuple[str, ...]
    rules: tuple[tuple[Rule, ...], ...]

    @classmethod
    def from_scenario(cls, scenario: Scenario) -> PhaseMachine:
        phases = scenario.phases.phases
        names = tuple(phases)
        rules = tuple(
            tuple(Rule(names.index(r.to), compile_condition(r.when)) for r in phases[p].switch) for p in names
        )
        return cls(
            names=names,
            initial=names.index(scenario.phases.initial),
            trees=tuple(phases[p].tree for p in names),
            rules=rules,
        )

    def switches(self, bb: Blackboard, rows: NDArray[np.intp], step: int) -> NDArray[np.int16]:
        """The phase each of ``rows`` moves to (its current phase where no rule holds)."""
        phase = bb["phase"][rows]
        out = phase.copy()
        for p, rules in enumerate(self.rules):
            if not rules:
                continue
            sel = np.flatnonzero(phase == p)
            if len(sel) == 0:
                continue
            undecided = np.ones(len(sel), dtype=bool)
            for rule in rules:
                hit = undecided & rule.test(bb, rows[sel], step)
                out[sel[hit]] = rule.target
                undecided &= ~hit
        return out
