"""Resynthesis off the service's thread: a synthesis the coordination layer needs is solved in a
worker, and the turn that needed it is taken again once it has landed.

A turn (or a resolution) that needs a synthesis not solved yet raises `SynthesisPending`; the
service puts the run back as it was before (`snapshot`, `restore`: the run state is immutable
data and a few containers), holds the agents concerned and lets the others take their turns.
When the worker is done, the turn is taken again from the same state: the coordination asks
for the same synthesis, finds it solved, and decides what it would have decided synchronously.

The worker is one thread. Each synthesis builds its controller on the BDD manager it creates
(`synth.builtin`), which nothing else touches until the result is handed over, and a result
is only read on the service's thread after its future is done: no two threads share a
manager. dd.cudd holds the GIL inside each C call, but a fixpoint is a Python loop of many
short calls, so the service's thread keeps getting its turn (bench/live_bench.py measures
the commands' latency while a synthesis is pending). One worker keeps the syntheses in the
order they were asked for.
"""

from __future__ import annotations

import copy
from collections.abc import Hashable, Mapping
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any

from teamsynth.compiler.compile import SpecCompileError
from teamsynth.runtime.resynthesis import (
    ResynthesisCoordination,
    Synthesis,
    Update,
    synthesize,
)
from teamsynth.runtime.team import Team
from teamsynth.runtime.world import World
from teamsynth.scenario.model import Objective, Scenario, Sight
from teamsynth.scenario.motion import State
from teamsynth.synth.backend import Backend
from teamsynth.synth.result import SynthOptions


class SynthesisPending(Exception):
    """A synthesis a decision needs is being solved in the worker."""


class WorkerResynthesis(ResynthesisCoordination):
    """The paper's resynthesis, each synthesis solved in a worker thread (module docstring).

    A synthesis is known by everything it is made from (the world's scenario and known
    obstacles, the agent, its objective, state and scout bit, the options with the variable
    order it starts from, the states and objectives of the teammates it models), so a turn
    taken again asks for the one it asked for before."""

    #: the worker's own bookkeeping, which putting a run back leaves as it is
    WORKER_STATE = frozenset({"_pool", "_jobs", "_missed", "_used", "blocking"})

    def __init__(self, scenario: Scenario, backend: Backend, options: SynthOptions):
        super().__init__(scenario, backend, options)
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="synthesis")
        self._jobs: dict[Hashable, Future[Synthesis]] = {}
        #: the jobs the decision being taken found unsolved, by agent
        self._missed: dict[str, set[Future[Synthesis]]] = {}
        #: the jobs whose results the decision being taken used
        self._used: set[Hashable] = set()
        #: wait for each synthesis in the caller's thread (the run's start, a starved turn)
        self.blocking = False

    def _solve(
        self,
        world: World,
        name: str,
        objective: Objective,
        state: State,
        scout: bool,
        options: SynthOptions,
        others: Mapping[str, State],
        other_objectives: Mapping[str, Objective],
    ) -> Synthesis:
        # a teammate the agent ignores is not in its spec: where it stands changes nothing
        agent = world.scenario.agent(name)
        modelled = sorted(n for n in others if agent.model_of(n).sight is not Sight.IGNORE)
        key = (
            world.scenario,
            world.known(),
            name,
            objective,
            state,
            scout,
            options,
            tuple((n, others[n], other_objectives.get(n)) for n in modelled),
        )
        job = self._jobs.get(key)
        if job is None:
            job = self._pool.submit(
                synthesize, world, name, objective, state, scout, self.backend, options,
                others=others, other_objectives=other_objectives,
            )  # fmt: skip
            self._jobs[key] = job
        if not self.blocking and not job.done():
            self._missed.setdefault(name, set()).add(job)
            raise SynthesisPending(name)
        self._used.add(key)
        return job.result()  # the worker is done with it: its manager is the caller's now

    def refresh(self, team: Team) -> Update:
        """Resynthesis as the base class decides it; first, every agent it will resynthesize
        is asked for at once, so that they are solved together, not one round each."""
        for agent in self.scenario.agents:
            if not self.up_to_date(team, agent):
                try:  # keep=False: asking must not learn an order (the key would change)
                    self._synthesize(team.world, agent.name, team, keep=False)
                except (SynthesisPending, SpecCompileError):
                    pass  # the base class's loop meets it again and decides
        return super().refresh(team)

    def missed(self) -> dict[str, frozenset[Future[Synthesis]]]:
        """The jobs the decision just abandoned waits for, by agent; forgotten here. Those it
        had found solved come with them, so that they are kept for the decision taken again
        (a job nobody waits for is let go when another decision stands)."""
        solved = {self._jobs[key] for key in self._used if key in self._jobs}
        missed = {name: frozenset(jobs | solved) for name, jobs in self._missed.items()}
        self._missed.clear()
        self._used.clear()
        return missed

    def commit(self, awaited: set[Future[Synthesis]]) -> None:
        """A decision stands: the results it used are dropped (their managers with them), and
        so are solved ones nobody waits for any more (the situation they were for is gone)."""
        self._jobs = {
            key: job
            for key, job in self._jobs.items()
            if key not in self._used and (not job.done() or job in awaited)
        }
        self._used.clear()
        self._missed.clear()

    def close(self) -> None:
        """No more syntheses; one under way finishes in its thread, unread."""
        self._pool.shutdown(wait=False, cancel_futures=True)


def snapshot(run: Any) -> dict[str, dict[str, Any]]:
    """What a decision may change in `run` and its coordination: their attributes, each
    container copied (the team state itself is immutable)."""
    return {
        "run": _copied(vars(run)),
        "coordination": _copied(vars(run.coordination)),
    }


def restore(run: Any, saved: dict[str, dict[str, Any]]) -> None:
    """`run` put back as `snapshot` saw it."""
    vars(run).update(saved["run"])
    own = WorkerResynthesis.WORKER_STATE
    vars(run.coordination).update({k: v for k, v in saved["coordination"].items() if k not in own})


def _copied(attributes: Mapping[str, Any]) -> dict[str, Any]:
    return {
        k: copy.copy(v) if isinstance(v, list | dict | set) else v for k, v in attributes.items()
    }
