"""The one registry of tiny example specs with their expected verdicts.

Every backend's contract tests (tests/support/backend_contract.py), the verifier and the end-to-end
tests iterate over `EXAMPLES`. Each entry's `why` is the hand derivation of both verdicts
from SLUGS's game, and is printed when a backend disagrees:

- a state is a valuation of the inputs and outputs; the environment moves first, choosing
  next inputs allowed by ENV_TRANS, then the system chooses next outputs allowed by SYS_TRANS
  (it sees the new inputs: a Mealy controller);
- an environment that breaks ENV_TRANS loses (env safety is an implication); a system with
  no move allowed by SYS_TRANS loses;
- the system wins an infinite play if, when every ENV_LIVENESS formula holds infinitely often,
  every SYS_LIVENESS formula does too; liveness formulas are evaluated on transitions, so they
  may mention primed variables; an empty liveness section is one TRUE formula;
- standard semantics: for every input valuation allowed by ENV_INIT, some output valuation
  allowed by SYS_INIT gives a winning state; robotics semantics (SLUGS's
  --sysInitRoboticsSemantics): every state allowed by ENV_INIT and SYS_INIT is winning.

All examples use the input `a` and the output `x`, so "a'" is the environment's next move and
"x'" the system's answer to it.
"""

from __future__ import annotations

from dataclasses import dataclass

from teamsynth.slugs.slugsin import Spec, parse_slugsin
from teamsynth.synth.result import Semantics, Verdict

R = Verdict.REALIZABLE
U = Verdict.UNREALIZABLE


@dataclass(frozen=True)
class Example:
    name: str
    slugsin: str
    standard: Verdict
    robotics: Verdict
    why: str

    def expected(self, semantics: Semantics) -> Verdict:
        return self.standard if semantics is Semantics.STANDARD else self.robotics

    def spec(self) -> Spec:
        return parse_slugsin(self.slugsin, f"<registry:{self.name}>")


def slugsin_of(**sections: str) -> str:
    """slugsin text with INPUT a, OUTPUT x and the given sections (one formula per line)."""
    text = "[INPUT]\na\n\n[OUTPUT]\nx\n"
    for name, body in sections.items():
        text += f"\n[{name.upper()}]\n{body.strip()}\n"
    return text


EXAMPLES: tuple[Example, ...] = (
    Example(
        "trivial_loop",
        slugsin_of(sys_init="x", sys_trans="x'", sys_liveness="x"),
        R,
        R,
        "The system starts with x and keeps x forever; the goal x holds at every step. Every "
        "state allowed by the init sections has x, so robotics semantics agrees.",
    ),
    Example(
        "dead_end",
        slugsin_of(sys_init="x", sys_trans="! x"),
        U,
        U,
        "SYS_TRANS allows moves only out of states without x, but SYS_INIT forces x: after the "
        "environment's first move (ENV_TRANS is TRUE, so it always has one) the system has none.",
    ),
    Example(
        "env_forces_dead_end",
        slugsin_of(sys_trans="| ! a' x'\n| ! a' ! x'"),
        U,
        U,
        "SYS_TRANS says a' -> x' and a' -> !x': once the environment sets a' the system has no "
        "move, and nothing stops the environment from doing so in its first move.",
    ),
    Example(
        "env_cannot_move",
        slugsin_of(env_trans="0", sys_trans="! x'", sys_liveness="x'"),
        R,
        R,
        "The goal x' is forbidden by SYS_TRANS, so with any environment move this would be "
        "lost; but ENV_TRANS is FALSE, so every environment move breaks the assumption and the "
        "system wins from every state (SLUGS's env safety is an implication): vacuously "
        "realizable under both semantics.",
    ),
    Example(
        "liveness_needs_assumption",
        slugsin_of(env_liveness="a'", sys_trans="| ! x' a'", sys_liveness="x'"),
        R,
        R,
        "The system may set x' only together with a' (x' -> a'), so the environment could "
        "block the goal x' by never setting a'; but then it breaks its liveness assumption a'. "
        "The strategy x' := a' meets x' whenever a' happens, infinitely often. No init "
        "constraints and SYS_TRANS only restricts x', so every initial state wins.",
    ),
    Example(
        "liveness_unrealizable",
        slugsin_of(sys_trans="| ! x' a'", sys_liveness="x'"),
        U,
        U,
        "liveness_needs_assumption without the assumption: the environment keeps a' false "
        "forever, so x' is never allowed; the empty ENV_LIVENESS (TRUE) holds, the system's "
        "goal never does. Safety is always satisfiable (x' false), so the loss is by liveness.",
    ),
    Example(
        "robotics_rejects_bad_initial_state",
        slugsin_of(sys_trans="x"),
        R,
        U,
        "After SLUGS's examples/semantics_diference.slugsin: SYS_TRANS allows moves only out of "
        "states with x (unprimed). Standard: the system picks x in its initial state and keeps "
        "x' forever. Robotics: the state !x is allowed by both (empty) init sections, and from "
        "it the system has no move after the environment's first move.",
    ),
    Example(
        "standard_rejects_sys_init_on_inputs",
        slugsin_of(sys_init="a"),
        U,
        R,
        "SYS_INIT mentions only the input a. Standard: ENV_INIT (empty) allows a false, and "
        "then no output valuation satisfies SYS_INIT. Robotics: only states with a must win, "
        "and with no safety and TRUE goals every state wins.",
    ),
    Example(
        "init_sections_agree",
        slugsin_of(env_init="a", sys_init="& a x", sys_trans="x'", sys_liveness="x'"),
        R,
        R,
        "ENV_INIT promises a, so SYS_INIT's demand on a can be met (unlike "
        "standard_rejects_sys_init_on_inputs); x' at every step meets SYS_TRANS and the goal.",
    ),
    Example(
        "primed_liveness_toggle",
        slugsin_of(env_liveness="a'", sys_liveness="& a' ^ x x'"),
        R,
        R,
        "The goal is a transition on which the environment sets a' and the system flips x. "
        "The system sees a' before it picks x' (Mealy), so x' := x xor a' flips x exactly on "
        "those transitions, which happen infinitely often by the assumption a'.",
    ),
    Example(
        "primed_liveness_env_blocks",
        slugsin_of(sys_liveness="& ! a' x'"),
        U,
        U,
        "The goal needs a transition with !a'; with no liveness assumption the environment "
        "sets a' at every step, so the goal never holds whatever the system does.",
    ),
    Example(
        "two_goals_follow_env",
        slugsin_of(env_liveness="a'\n! a'", sys_trans="! ^ x' a'", sys_liveness="x'\n! x'"),
        R,
        R,
        "SYS_TRANS forces x' = a', so each goal (x', then !x') holds exactly when the "
        "environment sets a' or clears it; the two assumptions say it does both infinitely "
        "often. Exercises goal switching in strategy extraction.",
    ),
)

BY_NAME = {e.name: e for e in EXAMPLES}
if len(BY_NAME) != len(EXAMPLES):
    raise ValueError("example names in the registry must be unique")
