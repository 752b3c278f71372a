"""One measurement in a fresh process: parse a spec, solve it with the built-in engine.

Run by bench/run.py as `python bench/worker.py MODE KIND PATH [--semantics S] [--timeout T]`,
so that peak memory and CPU time (read by the parent from this process's rusage) belong to one
spec. Prints one JSON object on stdout:

- `verdict`: the SynthResult's verdict value, or "error" (with `message`);
- `compile_cpu_s`: CPU seconds of compiling structured slugs to slugsin (structured only; SLUGS's
  figures in verdicts.tsv are for the compiled file, so this is reported apart);
- `parse_cpu_s`: CPU seconds of parsing the slugsin text;
- `solve_cpu_s`: CPU seconds inside `BuiltinBackend().solve` (plus writing the automaton's
  JSON text, in `explicit` mode, as SLUGS's `--explicitStrategy --jsonOutput` does; block
  by block, as `synthesize -o` writes it);
- `realizability_s`, `extraction_s`: the result's own wall-clock timings;
- sizes: `variables`, `winning_bdd_nodes`, `strategy_nodes`, `json_bytes`.

MODE is `check` (explicit=False, verdict_only=True, as `synthesize --check-only` solves),
`explicit` (explicit=True) or `baseline` (imports only: the interpreter's own footprint).
KIND is `slugsin` or `structured`.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path


def measure(mode: str, kind: str, path: Path, semantics: str, timeout: float | None) -> dict:
    from teamsynth.errors import TeamsynthError
    from teamsynth.slugs.automaton import automaton_json_chunks
    from teamsynth.slugs.slugsin import parse_slugsin
    from teamsynth.synth.builtin import BuiltinBackend
    from teamsynth.synth.result import Semantics, SynthOptions

    if mode == "baseline":
        return {"verdict": "baseline"}
    out: dict = {}
    try:
        text = path.read_text()
        if kind == "structured":
            from teamsynth.slugs.structured import compile_structured

            start = time.process_time()
            text = compile_structured(text, str(path))
            out["compile_cpu_s"] = time.process_time() - start
        start = time.process_time()
        spec = parse_slugsin(text, str(path))
        parsed = time.process_time()
        out["parse_cpu_s"] = parsed - start
        options = SynthOptions(
            semantics=Semantics(semantics),
            explicit=mode == "explicit",
            verdict_only=mode == "check",
            timeout=timeout,
        )
        result = BuiltinBackend().solve(spec, options)
        if result.strategy is not None:
            # formatted block by block, as `synthesize -o` writes it, and counted rather than
            # kept: a 5-million-node strategy's text is 2.5 GB
            out["json_bytes"] = sum(len(c) for c in automaton_json_chunks(result.strategy))
        out["solve_cpu_s"] = time.process_time() - parsed
    except TeamsynthError as e:
        out.update(verdict="error", message=str(e))
        return out
    out.update(
        verdict=result.verdict.value,
        message=result.message,
        realizability_s=result.timings.realizability_s,
        extraction_s=result.timings.extraction_s,
        variables=result.sizes.variables,
        winning_bdd_nodes=result.sizes.winning_bdd_nodes,
        strategy_nodes=result.sizes.strategy_nodes,
        log=result.log,
    )
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("mode", choices=("check", "explicit", "baseline"))
    p.add_argument("kind", choices=("slugsin", "structured"))
    p.add_argument("path", type=Path)
    p.add_argument("--semantics", default="standard", choices=("standard", "robotics"))
    p.add_argument("--timeout", type=float, default=None)
    args = p.parse_args(argv)
    report = measure(args.mode, args.kind, args.path, args.semantics, args.timeout)
    sys.stdout.write(json.dumps(report) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
