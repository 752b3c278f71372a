"""Random small GR(1) specs in slugsin text, for differential testing.

1-3 inputs and 1-3 outputs; 0-2 clauses per section, each mentioning only the variables
SLUGS allows there; prefix formulas over `! & | ^`, the constants, and now and then a memory
buffer (`$ 2 a & ? 0 b`).

Drawn as they come, about 87% of such specs are pure safety games: dropping their liveness
sections leaves the winning set as it is, so a bug in the engine's inner fixpoints would go
unseen. `random_spec` therefore draws a demand per spec (see DEMANDS) and resamples, with the
explicit oracle as the judge, until the spec meets it. Measured on seeds 0..299 (before: 40
and 27 of 300): setting both liveness sections to TRUE changes the winning set of 145,
setting ENV_LIVENESS alone to TRUE changes 129, one or the other 273 (91%); 112 are
realizable under standard semantics, 131 under robotics semantics. Resampling costs ~3 ms a
spec (the oracle is fast on 2-6 variables).
"""

from __future__ import annotations

import dataclasses
import random

from support.explicit_gr1 import ExplicitGame, build_game, win_fixpoint
from teamsynth.slugs.slugsin import parse_slugsin

INPUT_NAMES = ("a", "b", "c")
OUTPUT_NAMES = ("x", "y", "z")

#: per section: weights of 0, 1 and 2 clauses, and the range of formula depths
SECTION_SHAPE = {
    "ENV_INIT": ((5, 4, 1), (0, 2)),
    "SYS_INIT": ((4, 4, 2), (0, 2)),
    "ENV_TRANS": ((4, 4, 2), (1, 2)),
    "SYS_TRANS": ((3, 5, 2), (1, 2)),
    "ENV_LIVENESS": ((3, 4, 3), (0, 2)),
    "SYS_LIVENESS": ((1, 5, 4), (0, 2)),
}

#: what a spec must show, with the share of specs that must show it: setting both liveness
#: sections to TRUE changes the winning set; setting ENV_LIVENESS alone to TRUE changes it;
#: nothing (pure safety games and vacuous specs stay in the mix as edge cases). The first two
#: almost never hold together in games this small (1 in 3000 draws): an assumption that
#: matters usually makes its guarantee as easy as no guarantee at all.
DEMANDS = {"liveness": 45, "assumptions": 45, "none": 10}
#: candidates drawn per spec at most (a demand is met within ~12 draws on average); the last
#: candidate is kept if none meets it, so generation always ends
MAX_DRAWS = 400


def allowed_variables(section: str, inputs: list[str], outputs: list[str]) -> list[str]:
    """SLUGS's rule: ENV_INIT unprimed inputs; SYS_INIT unprimed inputs and outputs;
    ENV_TRANS those plus primed inputs; the other sections everything."""
    pre_in, pre_out = list(inputs), list(outputs)
    post_in = [v + "'" for v in inputs]
    post_out = [v + "'" for v in outputs]
    if section == "ENV_INIT":
        return pre_in
    if section == "SYS_INIT":
        return pre_in + pre_out
    if section == "ENV_TRANS":
        return pre_in + pre_out + post_in
    return pre_in + pre_out + post_in + post_out


def random_formula(rng: random.Random, names: list[str], depth: int, memory: int = 0) -> str:
    """Prefix formula text; `memory` is how many entries the innermost buffer holds."""
    roll = rng.random()
    if depth <= 0 or roll < 0.25:
        leaf = rng.random()
        if memory and leaf < 0.3:
            return f"? {rng.randrange(memory)}"
        if leaf > 0.93:
            return rng.choice("10")
        return rng.choice(names)
    op = rng.random()
    if op < 0.2:
        return "! " + random_formula(rng, names, depth - 1, memory)
    if op < 0.88:
        sym = rng.choice("&&||^")
        left = random_formula(rng, names, depth - 1, memory)
        return f"{sym} {left} {random_formula(rng, names, depth - 1, memory)}"
    size = rng.randint(1, 3)
    entries = [random_formula(rng, names, depth - 1, k) for k in range(size)]
    return f"$ {size} " + " ".join(entries)


def candidate_spec(rng: random.Random) -> str:
    """One spec as drawn, without any demand on it."""
    inputs = list(INPUT_NAMES[: rng.randint(1, 3)])
    outputs = list(OUTPUT_NAMES[: rng.randint(1, 3)])
    lines = ["[INPUT]", *inputs, "", "[OUTPUT]", *outputs, ""]
    for section, (weights, (low, high)) in SECTION_SHAPE.items():
        names = allowed_variables(section, inputs, outputs)
        count = rng.choices((0, 1, 2), weights)[0]
        lines.append(f"[{section}]")
        lines.extend(random_formula(rng, names, rng.randint(low, high)) for _ in range(count))
        lines.append("")
    return "\n".join(lines)


@dataclasses.dataclass(frozen=True)
class LivenessEffect:
    """Whether liveness, and the assumptions alone, change a game's winning set."""

    liveness: bool
    assumptions: bool


def liveness_changes_winning_set(game: ExplicitGame, win: int) -> bool:
    """Does setting both liveness sections to TRUE (a safety game) change the winning set?"""
    true = (game.all_transitions,)
    return win != win_fixpoint(dataclasses.replace(game, env_liveness=true, sys_liveness=true))


def assumptions_change_winning_set(game: ExplicitGame, win: int) -> bool:
    """Does setting ENV_LIVENESS alone to TRUE change the winning set?"""
    return win != win_fixpoint(dataclasses.replace(game, env_liveness=(game.all_transitions,)))


def liveness_effect(game: ExplicitGame) -> LivenessEffect:
    win = win_fixpoint(game)
    return LivenessEffect(
        liveness_changes_winning_set(game, win), assumptions_change_winning_set(game, win)
    )


def _meets(text: str, demand: str) -> bool:
    if demand == "none":
        return True
    game = build_game(parse_slugsin(text))
    if demand == "liveness":
        return liveness_changes_winning_set(game, win_fixpoint(game))
    return assumptions_change_winning_set(game, win_fixpoint(game))


def random_spec(rng: random.Random) -> str:
    """A candidate that meets a demand drawn from DEMANDS (resampled until it does)."""
    demand = rng.choices(list(DEMANDS), list(DEMANDS.values()))[0]
    for _ in range(MAX_DRAWS):
        text = candidate_spec(rng)
        if _meets(text, demand):
            break
    return text
