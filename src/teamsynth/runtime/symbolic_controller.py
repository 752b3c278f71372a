"""A controller that steps the built-in engine's strategy in memory, on its BDDs.

Used where an explicit automaton would be too large: a spec whose inputs the coordination
layer sets at run time (the assignable mode) has a successor per input valuation. The rules
are the explicit extraction's, so a step here is the step the automaton would take: the
first strategy layer's move for the current liveness rank, the least outputs (declaration
order, FALSE first), and the rank advanced past every guarantee the move satisfies.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property

from teamsynth.compiler.compile import AgentEncoding
from teamsynth.compiler.encoding import decode, encode
from teamsynth.runtime.controller import ControllerError
from teamsynth.runtime.progress_choice import ProgressChoice, next_states, targets_of
from teamsynth.scenario.model import Objective
from teamsynth.scenario.motion import State
from teamsynth.synth import cudd
from teamsynth.synth.builtin import SymbolicStrategy
from teamsynth.synth.choice import least_valuation
from teamsynth.synth.strategy import positional_strategies


@dataclass(eq=False)
class Stepper:
    """The per-goal move relations of one strategy (its first layers' moves), computed once.

    Not narrowed to the least outputs as extraction's are (`strategy.least_outputs`, which
    takes longer than the solve on an assignable spec): a step cofactors the relation on the
    state and the inputs and then takes the least outputs left (`least_valuation`), which is
    the same choice. A step needs only the cofactor (`moves_from`), so the relations are
    built only when asked for."""

    strategy: SymbolicStrategy

    @cached_property
    def moves(self) -> tuple[cudd.Function, ...]:
        sym = self.strategy.spec
        return tuple(s & sym.env_trans for s in positional_strategies(sym, self.strategy.iterates))

    def moves_from(self, rank: int, here: Mapping[str, bool]) -> cudd.Function:
        """`moves[rank]` at `here` (every unprimed bit and the primed inputs): the first of
        the rank's layers that has a move from here, conjoined with SYS_TRANS. The same
        function as cofactoring `moves`, without building the whole relations, which on a
        25x25 Digit's assignable spec took longer than the solve (20 s against 16 s): a step
        cofactors each layer it tries instead."""
        sym = self.strategy.spec
        mgr = sym.mgr
        if "moves" in self.__dict__:  # built already: one cofactor
            return mgr.let(dict(here), self.moves[rank])
        if mgr.let(dict(here), sym.env_trans) == mgr.false:
            return mgr.false
        sys_trans = mgr.let(dict(here), sym.sys_trans)
        for target in self.strategy.iterates.layers[rank]:
            moves = mgr.let(dict(here), target) & sys_trans
            if moves != mgr.false:
                return moves
        return mgr.false

    def holds(self, u: cudd.Function, bits: Mapping[str, bool]) -> bool:
        return self.strategy.spec.mgr.let(dict(bits), u) == self.strategy.spec.mgr.true


@dataclass(frozen=True)
class SymbolicController:
    agent: str
    objective: Objective
    encoding: AgentEncoding
    stepper: Stepper
    avoided: tuple[int, ...]
    #: the current state: a value for every input and output bit (unprimed names)
    bits: Mapping[str, bool]
    rank: int = 0
    #: how to choose among the moves the strategy allows: None, the extraction's least
    #: outputs; a ProgressChoice, the allowed move nearest the agent's target
    prefer: ProgressChoice | None = None

    @property
    def variables(self) -> tuple[str, ...]:
        return self.stepper.strategy.spec.pre

    def values(self) -> dict[str, int | bool]:
        return decode(self.variables, tuple(self.bits[v] for v in self.variables))

    @property
    def state(self) -> State:
        return self.encoding.state(self.values())

    def propose(self, inputs: Mapping[str, int | bool]) -> tuple[State, SymbolicController]:
        sym = self.stepper.strategy.spec
        primed = encode(sym.inputs, {**self.values(), **inputs}, primed=True)
        moves = self.stepper.moves_from(self.rank, {**self.bits, **primed})
        if moves == sym.mgr.false:
            raise ControllerError(
                f"{self.agent}'s strategy has no move for inputs {dict(inputs)} from {self.state}"
            )
        outputs, _ = least_valuation(sym.mgr, moves, [v + "'" for v in sym.outputs])
        if self.prefer is not None:
            outputs = self.preferred(self.prefer, moves, outputs)
        nxt = {**primed, **outputs}
        rank, goals = self.rank, sym.sys_liveness
        for _ in range(len(goals)):
            if not self.stepper.holds(goals[rank], {**self.bits, **nxt}):
                break
            rank = (rank + 1) % len(goals)
        moved = dataclasses.replace(self, bits={k[:-1]: v for k, v in nxt.items()}, rank=rank)
        return moved.state, moved

    def preferred(
        self, prefer: ProgressChoice, moves: cudd.Function, least: dict[str, bool]
    ) -> dict[str, bool]:
        """The outputs of the allowed move `prefer` takes (`moves`: the strategy's moves from
        here under the inputs observed; `least`: the extraction's choice among them)."""
        sym, enc = self.stepper.strategy.spec, self.encoding
        names = [v + "'" for v in sym.outputs]
        values = self.values()

        def motion_bits(state: State) -> dict[str, bool]:
            bits = encode(sym.outputs, {**values, **enc.values(state)}, primed=True)
            return {k: v for k, v in bits.items() if _is_motion(k, enc)}

        allowed = {}
        for s in next_states(enc.motion, prefer.grid, self.state):
            there = sym.mgr.let(motion_bits(s), moves)
            if there != sym.mgr.false:
                allowed[s] = there
        default = enc.state(decode(sym.outputs, tuple(least[v] for v in names)))
        targets = targets_of(self.objective, enc, values)
        chosen = prefer.choose(list(allowed), default, targets, self.avoided)
        if chosen == default:
            return least
        outputs, _ = least_valuation(sym.mgr, allowed[chosen], names)
        return {**outputs, **motion_bits(chosen)}

    def memory(self) -> tuple[tuple[tuple[str, bool], ...], int]:
        """The state's bits and the liveness goal it is at."""
        return tuple(sorted(self.bits.items())), self.rank

    def accepts(self, state: State, inputs: Mapping[str, int | bool]) -> SymbolicController | None:
        """This controller moved to `state`, if that move obeys SYS_TRANS and lands in the
        winning set (the liveness goal it is at kept); else None."""
        bits = landing(self.stepper.strategy, self.encoding, self.bits, inputs, state)
        return None if bits is None else dataclasses.replace(self, bits=bits)


def landing(
    strategy: SymbolicStrategy,
    encoding: AgentEncoding,
    bits: Mapping[str, bool],
    inputs: Mapping[str, int | bool],
    state: State,
) -> dict[str, bool] | None:
    """The bits after a move from `bits` to `state` that the strategy did not choose (a safe
    action), with the next `inputs`, if the move obeys SYS_TRANS and lands in the winning
    set; else None. The outputs other than motion are the least the move allows."""
    sym = strategy.spec
    mgr = sym.mgr
    current = decode(sym.pre, tuple(bits[v] for v in sym.pre))
    fixed = {**current, **inputs, **encoding.values(state)}
    motion = {
        k: v
        for k, v in encode(sym.pre, fixed, primed=True).items()
        if k[:-1] not in sym.outputs or _is_motion(k, encoding)
    }
    rest = mgr.let({**bits, **motion}, sym.sys_trans & sym.prime(strategy.iterates.winning))
    if rest == mgr.false:
        return None
    outputs, _ = least_valuation(mgr, rest, [v + "'" for v in sym.outputs if v + "'" not in motion])
    return {k[:-1]: v for k, v in {**motion, **outputs}.items()}


def _is_motion(primed_bit: str, encoding: AgentEncoding) -> bool:
    name = primed_bit[:-1].split("@", 1)[0]
    return name in {encoding.cell.name, *(v.name for v in (encoding.heading, encoding.moving) if v)}


def initial_bits(strategy: SymbolicStrategy) -> dict[str, bool]:
    """The least initial winning state, the one extraction would number first."""
    sym = strategy.spec
    start = strategy.iterates.winning & sym.sys_init & sym.env_init
    bits, rest = least_valuation(sym.mgr, start, sym.pre)
    if rest == sym.mgr.false:
        raise ControllerError("the strategy has no initial winning state")
    return bits
