"""An explanation of one spec, as data: its core, a sentence, the environment's play, the
sanity warnings; `to_json` is the one schema `teamsynth explain --json` prints (README)."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from teamsynth.compiler.compile import compile_agent
from teamsynth.explain.checks import sanity_checks
from teamsynth.explain.clauses import ClauseGame, ClauseInfo
from teamsynth.explain.core import find_core
from teamsynth.explain.describe import meaning
from teamsynth.explain.play import Play, winning_play
from teamsynth.explain.sources import Subject, agent_subject
from teamsynth.explain.words import sentence
from teamsynth.scenario.model import HiddenObstacle, Objective, Scenario
from teamsynth.scenario.motion import State


@dataclass(frozen=True)
class ExplainOptions:
    robotics: bool = False
    #: minimise the assumptions the core needs (else all of them are listed)
    assumptions: bool = True
    #: the environment's winning play
    play: bool = True
    #: well-separation and vacuity
    checks: bool = False


@dataclass(frozen=True)
class CheckWarning:
    kind: str
    message: str
    clauses: tuple[ClauseInfo, ...]


@dataclass(frozen=True)
class Explanation:
    subject: Subject
    realizable: bool
    robotics: bool
    guarantees: tuple[ClauseInfo, ...] = ()
    assumptions: tuple[ClauseInfo, ...] = ()
    sentence: str | None = None
    play: Play | None = None
    warnings: tuple[CheckWarning, ...] = ()
    #: games solved, and the seconds it all took
    solves: int = 0
    seconds: float = 0.0

    @property
    def core(self) -> tuple[ClauseInfo, ...]:
        return self.guarantees + self.assumptions

    def to_json(self) -> dict[str, Any]:
        return {
            "spec": self.subject.source,
            "agent": self.subject.agent,
            "verdict": "realizable" if self.realizable else "unrealizable",
            "semantics": "robotics" if self.robotics else "standard",
            "core": None
            if self.realizable
            else {
                "guarantees": [clause_json(c) for c in self.guarantees],
                "assumptions": [clause_json(c) for c in self.assumptions],
            },
            "sentence": self.sentence,
            "play": None if self.play is None else self.play.to_json(),
            "warnings": [
                {
                    "kind": w.kind,
                    "message": w.message,
                    "clauses": [clause_json(c) for c in w.clauses],
                }
                for w in self.warnings
            ],
            "solves": self.solves,
            "explain_s": round(self.seconds, 4),
        }


def clause_json(c: ClauseInfo) -> dict[str, Any]:
    origin = None
    if c.origin is not None:
        origin = {k: v for k, v in dataclasses.asdict(c.origin).items() if v not in (None, "", ())}
        if "targets" in origin:
            origin["targets"] = list(origin["targets"])
    return {
        "section": c.section,
        "line": c.line,
        "text": c.text,
        "origin": origin,
        "meaning": None if c.origin is None else meaning(c.origin),
    }


def explain(subject: Subject, options: ExplainOptions = ExplainOptions()) -> Explanation:
    """The explanation of `subject` (one realizable verdict when there is nothing to explain;
    the sanity checks run either way when asked for)."""
    began = time.monotonic()
    game = ClauseGame(subject.spec, subject.clauses, options.robotics)
    core = find_core(game, options.assumptions)
    game.forget_bounds()
    warnings: tuple[CheckWarning, ...] = ()
    if options.checks:
        warnings = tuple(
            CheckWarning(w.kind, w.message, tuple(game.clauses[i] for i in w.core))
            for w in sanity_checks(game)
        )
    if core is None:
        return Explanation(
            subject, True, options.robotics, warnings=warnings, solves=game.solves,
            seconds=time.monotonic() - began,
        )  # fmt: skip
    clauses = core.clauses(game)
    words = None
    if subject.compiled is not None and subject.scenario is not None:
        origins = [c.origin for c in clauses if c.origin is not None]
        words = sentence(subject.scenario, subject.compiled, origins)
    play = winning_play(game, core) if options.play else None
    return Explanation(
        subject,
        False,
        options.robotics,
        tuple(game.clauses[i] for i in core.guarantees),
        tuple(game.clauses[i] for i in core.assumptions),
        words,
        play,
        warnings,
        game.solves,
        time.monotonic() - began,
    )


def explain_agent(
    scenario: Scenario,
    agent: str,
    objective: Objective | None = None,
    known: Iterable[int | HiddenObstacle] = (),
    start: State | None = None,
    scout: bool = False,
    *,
    others: Mapping[str, State] | None = None,
    other_objectives: Mapping[str, Objective] | None = None,
    options: ExplainOptions = ExplainOptions(),
) -> Explanation:
    """An agent's spec as `compile_agent` makes it from these arguments, explained."""
    compiled = compile_agent(
        scenario, agent, objective, known, start, scout,
        others=others, other_objectives=other_objectives,
    )  # fmt: skip
    return explain(agent_subject(scenario, compiled), options)
