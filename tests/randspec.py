"""Random small GR(1) specs in slugsin text, for differential testing.

1-3 inputs and 1-3 outputs; 0-2 clauses per section, each mentioning only the variables
SLUGS allows there; prefix formulas over `! & | ^`, the constants, and now and then a memory
buffer (`$ 2 a & ? 0 b`). The mix is tuned so that roughly half of the specs are realizable
(standard semantics), so neither verdict dominates.
"""

from __future__ import annotations

import random

INPUT_NAMES = ("a", "b", "c")
OUTPUT_NAMES = ("x", "y", "z")

#: per section: weights of 0, 1 and 2 clauses, and the range of formula depths. Measured on
#: seeds 0..999: 44% realizable (standard), 52% (robotics); liveness changes the winning set
#: in ~14%, the environment's assumptions in ~10%; ENV_INIT ∧ SYS_INIT is empty in ~12%
#: (vacuously realizable, with an empty strategy: an edge case worth keeping).
SECTION_SHAPE = {
    "ENV_INIT": ((5, 4, 1), (0, 2)),
    "SYS_INIT": ((4, 4, 2), (0, 2)),
    "ENV_TRANS": ((4, 4, 2), (1, 2)),
    "SYS_TRANS": ((3, 5, 2), (1, 2)),
    "ENV_LIVENESS": ((3, 4, 3), (0, 2)),
    "SYS_LIVENESS": ((1, 5, 4), (0, 2)),
}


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


def random_spec(rng: random.Random) -> str:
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
