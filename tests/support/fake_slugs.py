#!/usr/bin/env python3
"""A stand-in for the `slugs` binary: SLUGS's command line, stderr and stdout, for tiny specs.

Tests run it as `sys.executable tests/support/fake_slugs.py [options] FILE` through a wrapper script
named `slugs`. It solves the game by brute force over explicit states, following SLUGS's
transition-based fixpoint and its strategy extraction, so the backend contract suite runs
without a real SLUGS (fine up to about six variables; it is a test double, not a solver).

It imitates what teamsynth's slugs backend relies on:
- the banner and one `RESULT: Specification is realizable.` / `... unrealizable.` line on
  stderr, exit status 0 for both verdicts;
- unknown options and option combinations SLUGS does not permit: an `Error: ...` line, exit 1;
- `--explicitStrategy --jsonOutput`: the JSON automaton on stdout when realizable;
- `--counterStrategy`: a counterstrategy in SLUGS's text layout on stdout when unrealizable
  (a placeholder listing the losing initial states, not a real counterstrategy).

Environment variables for the tests:
- FAKE_SLUGS_LOG: a file to which each call appends one JSON line {"argv", "input"};
- FAKE_SLUGS_MODE: `crash` (an error after the banner, exit 1), `sleep:SECONDS` (sleep, then
  carry on), `garbage` (text that is not SLUGS's, exit 0), `bad-json` (say realizable, print
  a broken automaton), `two-verdicts` (print both RESULT lines).
"""

from __future__ import annotations

import itertools
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "src"))

from teamsynth.errors import SpecSyntaxError  # noqa: E402
from teamsynth.slugs.formula import evaluate  # noqa: E402
from teamsynth.slugs.slugsin import Clause, Spec, parse_slugsin  # noqa: E402

BANNER = (
    "SLUGS: SmaLl bUt complete Gr(1) Synthesis tool (see the documentation for an author list)."
)
REALIZABLE = "RESULT: Specification is realizable."
UNREALIZABLE = "RESULT: Specification is unrealizable."
KNOWN = {"--explicitStrategy", "--jsonOutput", "--sysInitRoboticsSemantics", "--counterStrategy"}
#: the subset of SLUGS's permitted option combinations the fake implements (sorted, as SLUGS's)
PERMITTED = {
    (),
    ("--sysInitRoboticsSemantics",),
    ("--explicitStrategy",),
    ("--explicitStrategy", "--sysInitRoboticsSemantics"),
    ("--explicitStrategy", "--jsonOutput"),
    ("--explicitStrategy", "--jsonOutput", "--sysInitRoboticsSemantics"),
    ("--counterStrategy",),
    ("--counterStrategy", "--sysInitRoboticsSemantics"),
}

State = tuple[bool, ...]
Move = tuple[State, State]  # (pre-state, post-state): a transition


def err(line: str) -> None:
    print(line, file=sys.stderr)


class Game:
    """The spec over explicit states; sections become sets of states or transitions."""

    def __init__(self, spec: Spec):
        self.spec = spec
        self.names = spec.inputs + spec.outputs
        self.n_in = len(spec.inputs)
        self.states: list[State] = list(itertools.product((False, True), repeat=len(self.names)))
        self.moves: list[Move] = [(s, t) for s in self.states for t in self.states]
        self.env_init = {s for s in self.states if self.holds(spec.env_init, s)}
        self.sys_init = {s for s in self.states if self.holds(spec.sys_init, s)}
        self.env_trans = {m for m in self.moves if self.holds(spec.env_trans, *m)}
        self.sys_trans = {m for m in self.moves if self.holds(spec.sys_trans, *m)}
        self.assumptions = self.goals_of(spec.env_liveness)
        self.goals = self.goals_of(spec.sys_liveness)

    def holds(self, clauses: tuple[Clause, ...], pre: State, post: State | None = None) -> bool:
        valuation = dict(zip(self.names, pre, strict=True))
        if post is not None:
            valuation.update(zip((n + "'" for n in self.names), post, strict=True))
        return all(evaluate(c.formula, valuation) for c in clauses)

    def goals_of(self, clauses: tuple[Clause, ...]) -> list[set[Move]]:
        return [{m for m in self.moves if self.holds((c,), *m)} for c in clauses] or [
            set(self.moves)
        ]

    def cox(self, paths: set[Move]) -> set[State]:
        """States where, for every next input ENV_TRANS allows, some next output is in `paths`."""
        answered = {(s, t[: self.n_in]) for s, t in paths}
        return {
            s
            for s in self.states
            if all((s, t[: self.n_in]) in answered for t in self.states if (s, t) in self.env_trans)
        }

    def solve(self) -> tuple[set[State], list[tuple[int, set[Move]]]]:
        """nu Z. /\\_j mu Y. \\/_i nu X. cox(sys_trans & (G_j & Z' | Y' | !A_i & X')), as SLUGS."""
        z = set(self.states)
        while True:
            dump: list[tuple[int, set[Move]]] = []
            new_z = set(self.states)
            for j, goal in enumerate(self.goals):
                live = {m for m in goal if m[1] in z}
                y: set[State] = set()
                while True:
                    live |= {m for m in self.moves if m[1] in y}
                    good = set(y)
                    for assumption in self.assumptions:
                        x = set(self.states)
                        while True:
                            paths = {
                                m
                                for m in self.sys_trans
                                if m in live or (m[1] in x and m not in assumption)
                            }
                            new_x = self.cox(paths)
                            if new_x == x:
                                break
                            x = new_x
                        good |= x
                        dump.append((j, paths))
                    if good == y:
                        break
                    y = good
                new_z &= y
            if new_z == z:
                return z, dump
            z = new_z

    def realizable(self, winning: set[State], robotics: bool) -> bool:
        if robotics:
            return self.env_init & self.sys_init <= winning
        inputs = {s[: self.n_in] for s in self.env_init}
        good = {s[: self.n_in] for s in self.sys_init & winning}
        return inputs <= good

    def strategy(self, winning: set[State], dump: list[tuple[int, set[Move]]]) -> list[dict]:
        """SLUGS's extraction: per goal, the earliest dumped layer answering each input wins."""
        positional: list[set[Move]] = []
        for j in range(len(self.goals)):
            covered: set[tuple[State, State]] = set()
            chosen: set[Move] = set()
            for jj, paths in dump:
                if jj != j:
                    continue
                new = {(s, t[: self.n_in]) for s, t in paths} - covered
                chosen |= {(s, t) for s, t in paths if (s, t[: self.n_in]) in new}
                covered |= new
            positional.append(chosen)
        initial = [s for s in self.states if s in winning & self.sys_init & self.env_init]
        index = {(s, 0): i for i, s in enumerate(initial)}
        todo = [(s, 0) for s in initial]
        nodes: list[dict] = []
        while len(nodes) < len(todo):
            s, j = todo[len(nodes)]
            trans: list[int] = []
            answered: set[State] = set()
            for t in self.states:
                m = (s, t)
                if m not in positional[j] or m not in self.env_trans or t[: self.n_in] in answered:
                    continue
                answered.add(t[: self.n_in])
                k, first = j, True
                while (k != j or first) and m in self.goals[k]:
                    k, first = (k + 1) % len(self.goals), False
                if (t, k) not in index:
                    index[(t, k)] = len(todo)
                    todo.append((t, k))
                trans.append(index[(t, k)])
            nodes.append({"rank": j, "state": [int(v) for v in s], "trans": trans})
        return nodes


def print_json(names: tuple[str, ...], nodes: list[dict]) -> None:
    """The automaton laid out as SLUGS lays it out (tabs, blank lines and all)."""
    out = ['{"version": 0,\n "slugs": "0.0.1",\n\n']
    out.append(' "variables": [' + ", ".join(f'"{n}"' for n in names) + "],\n\n")
    out.append(' "nodes": {\n')
    for i, n in enumerate(nodes):
        state = ", ".join(map(str, n["state"]))
        trans = ", ".join(map(str, n["trans"]))
        out.append(f'"{i}": {{\n\t"rank": {n["rank"]},\n\t"state": [{state}],\n')
        out.append(f'\t"trans": [{trans}]\n}}' + ("," if i + 1 < len(nodes) else "") + "\n\n")
    out.append("}}\n")
    sys.stdout.write("".join(out))


def main(argv: list[str]) -> int:
    err(BANNER)
    log = os.environ.get("FAKE_SLUGS_LOG")
    options = sorted({a for a in argv if a.startswith("-")})
    files = [a for a in argv if not a.startswith("-")]
    text = Path(files[0]).read_text() if files and Path(files[0]).is_file() else None
    if log:
        with open(log, "a") as f:
            f.write(json.dumps({"argv": argv, "input": text}) + "\n")
    mode = os.environ.get("FAKE_SLUGS_MODE", "")
    if mode.startswith("sleep:"):
        time.sleep(float(mode.split(":", 1)[1]))
    for o in options:
        if o not in KNOWN:
            err(f"Error: Parameter '{o}' is unknown.\n")
            return 1
    if tuple(options) not in PERMITTED:
        err("Error: the chosen option combination is not permissible.")
        return 1
    if not files:
        err("Error: Error: Cannot load SLUGS input file - there has been no input file name given!")
        return 1
    if text is None:
        err(f"Error: Cannot open input file '{files[0]}'")
        return 1
    if mode == "crash":
        err("Error: Internal error: Could not establish realizability/unrealizability.")
        return 1
    if mode == "garbage":
        err("Segmentation fault? No: just some text slugs would never print.")
        print("hello")
        return 0
    try:
        game = Game(parse_slugsin(text, files[0]))
    except SpecSyntaxError as e:
        err(f"Error: {e}")
        return 1
    winning, dump = game.solve()
    robotics = "--sysInitRoboticsSemantics" in options
    if "--counterStrategy" in options:  # SLUGS computes the environment's fixpoint here
        realizable = game.realizable(winning, robotics)
        err(REALIZABLE if realizable else UNREALIZABLE)
        if not realizable:
            for i, s in enumerate(sorted(game.env_init & game.sys_init - winning)):
                vals = ", ".join(f"{n}:{int(v)}" for n, v in zip(game.names, s, strict=True))
                print(f"State {i} with rank (0,0) -> <{vals}>\n\tWith successors : ")
        return 0
    realizable = game.realizable(winning, robotics)
    if mode == "two-verdicts":
        err(REALIZABLE)
        err(UNREALIZABLE)
        return 0
    err(REALIZABLE if realizable or mode == "bad-json" else UNREALIZABLE)
    if mode == "bad-json":
        print('{"version": 0, "slugs": "0.0.1", "variables": ["a"], "nodes": {"0": {')
    elif realizable and "--explicitStrategy" in options:
        nodes = game.strategy(winning, dump)
        if "--jsonOutput" in options:
            print_json(game.names, nodes)
        else:
            for i, n in enumerate(nodes):
                vals = ", ".join(f"{k}:{v}" for k, v in zip(game.names, n["state"], strict=True))
                print(f"State {i} with rank {n['rank']} -> <{vals}>")
                print("\tWith successors : " + ", ".join(map(str, n["trans"])))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
