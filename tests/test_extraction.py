"""Strategy extraction a batch at a time (numpy) against the one-node-at-a-time construction.

The one-by-one construction (`extract(..., bulk=False)`: a CUDD cofactor per node, then its
paths) is the oracle: on random liveness-heavy specs, on the benchmark's grids with and
without the moving obstacle, and with every internal knob turned (how often paths are
merged, how early a band of levels ends, the batch size, the transitions moved to a file),
the fast path must write the same automaton byte for byte.
"""

from __future__ import annotations

import pickle
import random

import numpy as np
import pytest

from support.bench_modules import bench_module
from support.randspec import random_spec
from teamsynth.slugs.automaton import Automaton, automaton_to_json
from teamsynth.slugs.slugsin import parse_slugsin
from teamsynth.synth import cudd, exploration, successors
from teamsynth.synth.choice import sorted_codes
from teamsynth.synth.fixpoint import WinningIterates, realizable, winning_set
from teamsynth.synth.strategy import extract, least_outputs, positional_strategies
from teamsynth.synth.symbolic import SymbolicSpec, build


def gridgen():
    return bench_module("gridgen")


def solved(text: str) -> tuple[SymbolicSpec, WinningIterates] | None:
    """The spec's BDDs and iterates if it is realizable (standard semantics), else None."""
    sym = build(parse_slugsin(text, "<test>"))
    it = winning_set(sym)
    if not realizable(sym, it.winning, robotics=False):
        return None
    cudd.set_reordering(sym.mgr, False)
    return sym, it


def both_ways(sym: SymbolicSpec, it: WinningIterates) -> tuple[Automaton, Automaton]:
    return extract(sym, it, bulk=True), extract(sym, it, bulk=False)


def realizable_random_specs(count: int) -> list[tuple[int, str]]:
    out = []
    seed = 0
    while len(out) < count:
        text = random_spec(random.Random(seed))
        if solved(text) is not None:
            out.append((seed, text))
        seed += 1
    return out


RANDOM = realizable_random_specs(40)


@pytest.mark.parametrize(("seed", "text"), RANDOM, ids=[f"seed{s}" for s, _ in RANDOM])
def test_batches_write_the_automaton_one_by_one_expansion_writes(seed: int, text: str) -> None:
    sym, it = solved(text)
    fast, slow = both_ways(sym, it)
    assert isinstance(fast.nodes, exploration.StrategyNodes), "the fast path was not taken"
    assert automaton_to_json(fast) == automaton_to_json(slow), text
    assert fast == slow


def test_random_specs_cover_several_goals_and_ranks() -> None:
    """The comparison above means little unless ranks really advance in it."""
    several = 0
    for _, text in RANDOM:
        sym, it = solved(text)
        ranks = {n.rank for n in extract(sym, it).nodes}
        several += len(ranks) > 1
    assert several >= 5


@pytest.mark.parametrize("band", [1, 2, 3])
@pytest.mark.parametrize("batch", [1, 3])
@pytest.mark.parametrize("growth", [0, 2])
def test_merging_paths_often_and_tiny_batches_change_nothing(
    band: int, batch: int, growth: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    """growth 0 ends every band after its first level with a node on it."""
    monkeypatch.setattr(successors, "BAND", band)
    monkeypatch.setattr(successors, "GROWTH", growth)
    monkeypatch.setattr(exploration, "BATCH", batch)
    for _, text in RANDOM[:15]:
        sym, it = solved(text)
        fast, slow = both_ways(sym, it)
        assert automaton_to_json(fast) == automaton_to_json(slow), text


@pytest.mark.parametrize("n", [4, 5, 8])
@pytest.mark.parametrize("moving", [False, True])
def test_grids_with_and_without_the_moving_obstacle(n: int, moving: bool) -> None:
    sym, it = solved(gridgen().grid_spec(n, moving))
    fast, slow = both_ways(sym, it)
    assert len(fast.nodes) > n
    assert automaton_to_json(fast) == automaton_to_json(slow)


def test_transitions_kept_in_a_file_read_back_the_same(monkeypatch: pytest.MonkeyPatch) -> None:
    sym, it = solved(gridgen().grid_spec(5, True))
    in_memory = automaton_to_json(extract(sym, it))
    monkeypatch.setattr(exploration, "_SPOOL_BYTES", 16)
    on_disk = extract(sym, it)
    assert on_disk.nodes._store.file._rolled, "the store did not move to a file"
    assert automaton_to_json(on_disk) == in_memory


def test_nodes_read_by_index_slice_and_iteration_agree() -> None:
    sym, it = solved(gridgen().grid_spec(4, True))
    nodes = extract(sym, it).nodes
    listed = tuple(nodes)
    assert len(listed) == len(nodes) > 10
    assert [nodes[i] for i in range(len(nodes))] == list(listed)
    assert nodes[-1] == listed[-1] and nodes[2:5] == listed[2:5]
    assert nodes == listed and listed == nodes
    assert sum(len(n.trans) for n in listed) == nodes.transitions
    with pytest.raises(IndexError):
        nodes[len(nodes)]
    # another process gets the plain tuple
    assert pickle.loads(pickle.dumps(nodes)) == listed


def test_successors_list_every_satisfying_next_state_in_order() -> None:
    """`successors` on a strategy's moves equals the cofactor's paths, state by state."""
    sym, it = solved(gridgen().grid_spec(4, True))
    moves = least_outputs(sym, positional_strategies(sym, it)[0] & sym.env_trans)
    levels = successors.Levels.of(sym.mgr, sym.pre)
    arrays = successors.BddArrays.of(moves, levels)
    states = np.array(sorted_codes(sym.mgr, it.winning, sym.pre)[::7], dtype=np.int64)
    owner, target = successors.successors(arrays, levels, states)
    width = len(sym.pre)
    for i in range(0, len(states), 5):
        bits = [(int(states[i]) >> (width - 1 - k)) & 1 for k in range(width)]
        here = dict(zip(sym.pre, map(bool, bits), strict=True))
        want = sorted_codes(sym.mgr, sym.mgr.let(here, moves), sym.post)
        assert target[owner == i].tolist() == want


def test_holds_evaluates_a_transition_predicate_on_explicit_pairs() -> None:
    sym, it = solved(gridgen().grid_spec(4, True))
    levels = successors.Levels.of(sym.mgr, sym.pre)
    goal = sym.sys_liveness[0]
    arrays = successors.BddArrays.of(goal, levels)
    rng = np.random.default_rng(1)
    width = len(sym.pre)
    states = rng.integers(0, 1 << width, 200)
    targets = rng.integers(0, 1 << width, 200)
    got = successors.holds(arrays, levels, states, targets)
    for s, t, g in zip(states.tolist(), targets.tolist(), got.tolist(), strict=True):
        bits = {}
        for k, name in enumerate(sym.pre):
            bits[name] = bool((s >> (width - 1 - k)) & 1)
            bits[name + "'"] = bool((t >> (width - 1 - k)) & 1)
        assert (sym.mgr.let(bits, goal) == sym.mgr.true) == g


def test_states_too_wide_for_int64_codes_go_one_by_one() -> None:
    assert exploration.fits(40, 3)
    assert not exploration.fits(60, 1)
