"""The draws kernel: both versions give ``rng.uniform``'s bits for every robot and draw (its hash
is repeated there, and this holds the copy to the original), and the tick context's draws are it."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from swarmbt import rng
from swarmbt.kernels import draws

SEEDS = st.integers(0, 2**64 - 1)


@settings(max_examples=60, deadline=None)
@given(hnp.arrays(np.uint64, st.integers(1, 4), elements=SEEDS), st.integers(0, 2**48 + 5), st.data(),
       st.integers(0, 2**40), st.lists(st.integers(0, 2**33), max_size=4))
def test_both_are_rng_uniform(seeds: np.ndarray, step: int, data: st.DataObject, stream: int,
                              codes: list[int]) -> None:
    m = data.draw(st.integers(0, 10))
    world = np.array(data.draw(st.lists(st.integers(0, len(seeds) - 1), min_size=m, max_size=m)), dtype=np.intp)
    robot = np.array(data.draw(st.lists(st.integers(0, 5000), min_size=m, max_size=m)), dtype=np.intp)
    keys = rng.step_prefix_u64(seeds, step)
    want = np.array([rng.uniform(seeds[world], step, stream, robot, d) for d in codes]).reshape(len(codes), m)
    for version in (draws.uniforms_reference, draws._uniforms_compiled):
        got = version(keys, world, robot, stream, codes)
        assert got.shape == want.shape and got.tobytes() == want.tobytes()


def test_a_tick_context_draws_through_it() -> None:
    from tests.bt_doubles import blank_context

    ctx = blank_context(17, worlds=3, n=4)
    idx = np.array([1, 5, 6, 11])
    u0, u2 = ctx.uniforms(99, idx, (0, 2))
    assert u0.tobytes() == rng.uniform(ctx.seeds[ctx.world_of[idx]], 17, 99, ctx.local[idx], 0).tobytes()
    assert u2.tobytes() == rng.uniform(ctx.seeds[ctx.world_of[idx]], 17, 99, ctx.local[idx], 2).tobytes()
    assert ctx.uniform(99, idx, 2).tobytes() == u2.tobytes()
