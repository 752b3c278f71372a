"""The benchmark's grid generator writes slugsin that parses and that the engine solves."""

from __future__ import annotations

import pytest

from support.bench_modules import bench_module
from teamsynth.slugs.slugsin import parse_slugsin
from teamsynth.synth.builtin import BuiltinBackend
from teamsynth.synth.result import SynthOptions, Verdict

gridgen = bench_module("gridgen")


@pytest.mark.parametrize("n", [3, 4, 5, 8, 16])
@pytest.mark.parametrize("moving", [False, True])
def test_grid_spec_parses_with_slugs_bit_names(n: int, moving: bool) -> None:
    spec = parse_slugsin(gridgen.grid_spec(n, moving), f"grid{n}")
    bits = (n - 1).bit_length()
    names = gridgen.bit_names("x", 0, n - 1) + gridgen.bit_names("y", 0, n - 1)
    assert spec.outputs == tuple(names)
    assert spec.outputs[0] == f"x@0.0.{n - 1}" and spec.outputs[bits] == f"y@0.0.{n - 1}"
    assert len(spec.inputs) == (2 * bits if moving else 0)
    assert len(spec.sys_liveness) == 2
    assert len(spec.env_liveness) == (1 if moving else 0)


def test_layout_keeps_goals_and_home_free_and_connected() -> None:
    for n in (8, 16, 32):
        lay = gridgen.layout(n)
        assert lay.walls, "from 8 on the walls make a serpentine"
        for cell in (*lay.goals, lay.home):
            assert not lay.blocked(cell)
        assert gridgen._connected(n, {c for c in _cells(n) if lay.blocked(c)})


def _cells(n: int):
    return ((x, y) for x in range(n) for y in range(n))


@pytest.mark.parametrize("moving", [False, True])
def test_small_grid_is_realizable_with_the_builtin_engine(moving: bool) -> None:
    spec = parse_slugsin(gridgen.grid_spec(8, moving), "grid8")
    result = BuiltinBackend().solve(spec, SynthOptions(explicit=False))
    assert result.verdict is Verdict.REALIZABLE, result.message


def test_obstacle_that_never_goes_home_can_block_the_patrol() -> None:
    """Without the environment's liveness the obstacle may sit on a goal corner for ever."""
    text = gridgen.grid_spec(4, moving=True)
    head, rest = text.split("[ENV_LIVENESS]")
    text = head + "[SYS_LIVENESS]" + rest.split("[SYS_LIVENESS]")[1]
    result = BuiltinBackend().solve(parse_slugsin(text, "grid4"), SynthOptions(explicit=False))
    assert result.verdict is Verdict.UNREALIZABLE


def test_explicit_strategy_of_a_tiny_grid() -> None:
    spec = parse_slugsin(gridgen.grid_spec(4, moving=False), "grid4")
    result = BuiltinBackend().solve(spec, SynthOptions(explicit=True))
    assert result.verdict is Verdict.REALIZABLE and result.strategy is not None
    assert len(result.strategy.nodes) > 0


def test_successor_and_comparisons_agree_with_integers() -> None:
    """The bit formulas, evaluated on every code of a 3-bit number."""
    a, b = ["a0", "a1", "a2"], ["b0", "b1", "b2"]
    text = "\n".join(
        [
            "[INPUT]",
            *a,
            *b,
            "[ENV_INIT]",
            gridgen.successor(a, b),
            gridgen.at_most(a, 5),
            gridgen.at_least(a, 3),
            gridgen.equals(a, b),
        ]
    )
    spec = parse_slugsin(text)
    succ, le5, ge3, eq = (c.formula for c in spec.env_init)
    for u in range(8):
        for v in range(8):
            env = {f"a{i}": bool(u >> i & 1) for i in range(3)}
            env |= {f"b{i}": bool(v >> i & 1) for i in range(3)}
            assert _eval(succ, env) == (v == u + 1)
            assert _eval(eq, env) == (u == v)
        assert _eval(le5, env) == (u <= 5)
        assert _eval(ge3, env) == (u >= 3)


def _eval(f, env: dict[str, bool]) -> bool:
    if f.op in ("1", "0"):
        return f.op == "1"
    if f.op == "var":
        return env[f.name]
    if f.op == "!":
        return not _eval(f.args[0], env)
    x, y = (_eval(g, env) for g in f.args)
    return {"&": x and y, "|": x or y, "^": x != y}[f.op]
