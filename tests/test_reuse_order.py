"""Resynthesis starts each agent's solve from the variable order its last one settled on
(SynthOptions.reuse_order): the solves take that order, and the run is the same without it."""

from __future__ import annotations

import dataclasses

from support.scenario_cases import scenario_run
from teamsynth.runtime import resynthesis
from teamsynth.runtime.executor import simulate
from teamsynth.synth.builtin import SymbolicStrategy
from teamsynth.synth.order import current_order, following


def test_a_resynthesis_starts_from_the_order_the_agent_s_last_solve_of_its_kind_ended_with(
    monkeypatch,
):
    solved = []  # per solve on BDDs: agent, kind of objective, start order given, order ended
    synthesize = resynthesis.synthesize

    def recording(world, agent, objective, state, scout, backend, options, **kwargs):
        s = synthesize(world, agent, objective, state, scout, backend, options, **kwargs)
        if isinstance(s.result.symbolic, SymbolicStrategy):
            sym = s.result.symbolic.spec
            solved.append(
                (agent, type(objective), options.start_order, sym, current_order(sym.mgr))
            )
        return s

    monkeypatch.setattr(resynthesis, "synthesize", recording)
    case = scenario_run("three_belief")
    with_reuse = simulate(case.case.scenario(), case.options)
    ended_by_kind: dict[tuple, tuple[str, ...]] = {}
    latest: dict[str, tuple[str, ...]] = {}
    reused = 0
    for agent, kind, given, sym, ended in solved:
        before = ended_by_kind.get((agent, kind), latest.get(agent))
        if before is None:
            assert given is None, "an agent's first solve starts from the engine's own order"
        else:
            assert given is not None
            # the last order of the kind (else the agent's last) leads, and is kept as it is
            assert [v for v in given if v in before] == list(before)
            assert ended == tuple(following(given, sym.spec))
            assert not sym.mgr.configure()["reordering"]
            reused += 1
        ended_by_kind[(agent, kind)] = latest[agent] = ended
    assert reused, "some agent was resynthesized on BDDs"

    synth = dataclasses.replace(case.options.synth, reuse_order=False)
    monkeypatch.setattr(resynthesis, "synthesize", synthesize)
    without = simulate(case.case.scenario(), dataclasses.replace(case.options, synth=synth))
    assert with_reuse.outcome == without.outcome
    assert [t.agents for t in with_reuse.trace.ticks] == [t.agents for t in without.trace.ticks]
