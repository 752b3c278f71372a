"""SLUGS side by side: the same spec, in a fresh `slugs` process, in the same bench run.

Used by bench/run.py when TEAMSYNTH_SLUGS names a slugs binary. CPU time and peak memory come
from the child's rusage, as for teamsynth's own worker; the verdict from SLUGS's RESULT line,
read by the slugs backend's parser (which fails loudly on text it does not recognise).
Structured-slugs files are compiled to slugsin by teamsynth first: the binary reads slugsin.
"""

from __future__ import annotations

import statistics
from dataclasses import dataclass
from pathlib import Path

from child import run_child


@dataclass(frozen=True)
class SlugsRun:
    status: str  # ok, timeout, error
    verdict: str  # realizable, unrealizable, or the status
    cpu_s: float
    wall_s: float
    maxrss_mib: float
    message: str = ""


def slugs_binary(given: str | None) -> str:
    """The binary: `given`, else $TEAMSYNTH_SLUGS, else `slugs` on PATH (BackendNotFound)."""
    from teamsynth.synth.slugs_backend import find_slugs

    return find_slugs(given)


def slugsin_input(kind: str, path: Path, directory: Path) -> Path:
    """A slugsin file SLUGS can read: `path` itself, or its compilation into `directory`."""
    if kind == "slugsin":
        return path
    from teamsynth.slugs.structured import compile_structured

    directory.mkdir(parents=True, exist_ok=True)
    out = directory / (path.stem + ".slugsin")
    out.write_text(compile_structured(path.read_text(), str(path)))
    return out


def flags(mode: str, semantics: str) -> list[str]:
    """`check`: realizability only; `explicit`: the JSON strategy, as teamsynth's worker."""
    out = ["--explicitStrategy", "--jsonOutput"] if mode == "explicit" else []
    if semantics == "robotics":
        out.append("--sysInitRoboticsSemantics")
    return out


def run_slugs(binary: str, path: Path, mode: str, semantics: str, limit_s: float) -> SlugsRun:
    from teamsynth.errors import TeamsynthError
    from teamsynth.synth.slugs_backend import parse_verdict

    child = run_child([binary, *flags(mode, semantics), str(path)], limit_s)
    if child.killed:
        return SlugsRun("timeout", "timeout", child.cpu_s, child.wall_s, child.maxrss_mib,
                        f"killed after {child.wall_s:.0f} s")  # fmt: skip
    if child.exit_code != 0:
        return SlugsRun("error", "error", child.cpu_s, child.wall_s, child.maxrss_mib,
                        child.tail())  # fmt: skip
    try:
        verdict = parse_verdict(child.stderr).value
    except TeamsynthError as e:
        return SlugsRun("error", "error", child.cpu_s, child.wall_s, child.maxrss_mib, str(e))
    return SlugsRun("ok", verdict, child.cpu_s, child.wall_s, child.maxrss_mib)


def measure_slugs(
    binary: str, path: Path, mode: str, semantics: str, limit_s: float, repeat: int
) -> SlugsRun:
    """The median CPU time of `repeat` runs (stopping at the first that fails)."""
    runs = []
    for _ in range(repeat):
        runs.append(run_slugs(binary, path, mode, semantics, limit_s))
        if runs[-1].status != "ok":
            return runs[-1]
    verdicts = {r.verdict for r in runs}
    return SlugsRun(
        "ok",
        verdicts.pop() if len(verdicts) == 1 else "inconsistent",
        statistics.median(r.cpu_s for r in runs),
        statistics.median(r.wall_s for r in runs),
        statistics.median(r.maxrss_mib for r in runs),
    )
