"""Imports only go down (DESIGN.md §5): formats (slugs) < scenario < compiler < synth <
runtime < view < cli, with the shared helpers below them all. Every import counts, a lazy
one inside a function or one under TYPE_CHECKING included: each is a dependency a reader
of the lower layer has to know about."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = SRC / "teamsynth"

#: each part of teamsynth and its rank; a module may import only from ranks at or below its own
RANKS = {
    "__init__": 0,
    "budget": 0,
    "errors": 0,
    "io": 0,
    "graphs": 0,
    "slugs": 1,
    "scenario": 2,
    "compiler": 3,
    "synth": 4,
    # explanations reuse the engine (synth); the run's operator-needed outcome carries one
    "explain": 4.5,
    "runtime": 5,
    # campaigns run scenarios (a worker simulates) and hand plain results up to view and cli
    "campaign": 5.5,
    # live mode drives the runtime's executor from robots' reports; only the CLI starts it
    "live": 5.7,
    "view": 6,
    "cli": 7,
}


def module_name(path: Path, src: Path) -> str:
    parts = path.relative_to(src).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def part_of(module: str) -> str:
    """The layer a `teamsynth...` module belongs to ('__init__' for the package itself)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def is_module(name: str, src: Path) -> bool:
    path = src.joinpath(*name.split("."))
    return path.with_suffix(".py").is_file() or (path / "__init__.py").is_file()


def imported(
    tree: ast.AST, module: str, is_package: bool, src: Path = SRC
) -> list[tuple[int, str]]:
    """(line, module) of every teamsynth module `tree` imports, relative imports resolved;
    `from package import name` counts as importing package.name where that is a module."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = module.split(".")
            base = base[: len(base) - node.level + (1 if is_package else 0)] if node.level else []
            target = ".".join(base + ([node.module] if node.module else []))
            for a in node.names:
                name = f"{target}.{a.name}"
                found.append((node.lineno, name if is_module(name, src) else target))
    ours = [(line, name) for line, name in found if name.split(".")[0] == "teamsynth"]
    return list(dict.fromkeys(ours))  # two names from one module: one import


def upward_imports(package: Path = PACKAGE) -> list[str]:
    """`file:line: importer (layer) imports imported (layer)` for each import that goes up."""
    src = package.parent
    problems = []
    for path in sorted(package.rglob("*.py")):
        module = module_name(path, src)
        here = part_of(module)
        tree = ast.parse(path.read_text(), str(path))
        for line, name in imported(tree, module, path.name == "__init__.py", src):
            there = part_of(name)
            if RANKS[there] > RANKS[here]:
                where = path.relative_to(src)
                problems.append(f"{where}:{line}: {module} ({here}) imports {name} ({there})")
    return problems


def test_every_part_of_the_package_has_a_rank() -> None:
    modules = {p.stem for p in PACKAGE.glob("*.py")}
    packages = {p.parent.name for p in PACKAGE.glob("*/__init__.py")}
    parts = modules | packages
    assert parts == set(RANKS), "give each new part of teamsynth a rank in RANKS"


def test_imports_only_go_down() -> None:
    problems = upward_imports()
    assert problems == [], "imports that go up a layer:\n" + "\n".join(problems)


@pytest.mark.parametrize(
    ("source", "expected"),
    [
        ("from teamsynth.view.terminal import render_result", ["teamsynth.view.terminal"]),
        ("import teamsynth.runtime.world", ["teamsynth.runtime.world"]),
        ("from teamsynth import cli", ["teamsynth.cli"]),
        ("from teamsynth.cli import exits", ["teamsynth.cli.exits"]),
        ("def f():\n    from ..view import plot", ["teamsynth.view.plot"]),
        ("from teamsynth import __version__", ["teamsynth"]),
        ("from . import cudd", ["teamsynth.synth.cudd"]),
        ("import numpy", []),
    ],
)
def test_the_import_reader_finds_each_kind_of_import(source: str, expected: list[str]) -> None:
    found = imported(ast.parse(source), "teamsynth.synth.run", is_package=False)
    assert [name for _, name in found] == expected


def test_an_upward_import_is_reported_with_its_place(tmp_path: Path) -> None:
    fake = tmp_path / "teamsynth"
    (fake / "synth").mkdir(parents=True)
    (fake / "synth" / "run.py").write_text("import os\nfrom teamsynth.view.terminal import x\n")
    assert upward_imports(fake) == [
        "teamsynth/synth/run.py:2: teamsynth.synth.run (synth) imports "
        "teamsynth.view.terminal (view)"
    ]


def test_the_cli_package_is_one_layer_the_top(tmp_path: Path) -> None:
    """Its modules import each other freely; nothing below imports any of them."""
    fake = tmp_path / "teamsynth"
    (fake / "cli").mkdir(parents=True)
    (fake / "view").mkdir()
    (fake / "cli" / "__init__.py").write_text("from teamsynth.cli.runs import simulate\n")
    (fake / "cli" / "runs.py").write_text("from teamsynth.cli import exits\n")
    (fake / "cli" / "exits.py").write_text("")
    (fake / "view" / "live.py").write_text("from teamsynth.cli.exits import EXIT_BUG\n")
    assert RANKS["cli"] == max(RANKS.values())
    assert upward_imports(fake) == [
        "teamsynth/view/live.py:1: teamsynth.view.live (view) imports teamsynth.cli.exits (cli)"
    ]
