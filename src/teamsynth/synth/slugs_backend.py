"""The `slugs` backend: an external SLUGS binary, run on a slugsin file in a temporary directory.

What this module relies on, as SLUGS's sources state it (VerifiableRobotics/slugs: src/main.cpp,
src/synthesisContextBasics.cpp, src/extensionExtractExplicitStrategy.hpp,
src/extensionExtractExplicitCounterstrategy.hpp):

- the verdict is one line on stderr, `RESULT: Specification is realizable.` or
  `RESULT: Specification is unrealizable.`, and the exit status is 0 for both verdicts; errors
  print `Error: ...` on stderr and exit with status 1;
- options are looked up, as a sorted set, in a fixed list of permitted combinations; the ones
  used here are `--explicitStrategy --jsonOutput [--sysInitRoboticsSemantics]` and
  `--counterStrategy [--sysInitRoboticsSemantics]` (`--counterStrategy --jsonOutput` is not
  permitted);
- with `--explicitStrategy --jsonOutput` and no output file, the automaton goes to stdout, only
  when the spec is realizable; `--counterStrategy` prints the environment's strategy as text
  (`State 0 with rank (0,0) -> <a:0, ...>`), only when it is unrealizable.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import time
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from tempfile import TemporaryDirectory

from teamsynth.errors import AutomatonFormatError, BackendFailure, BackendNotFound
from teamsynth.slugs.automaton import Automaton, automaton_from_json
from teamsynth.slugs.slugsin import Spec, write_slugsin
from teamsynth.synth.backend import Capabilities, CheckedBackend
from teamsynth.synth.result import Semantics, Sizes, SynthOptions, SynthResult, Timings, Verdict

#: environment variable naming the slugs binary (after `--slugs`, before PATH)
SLUGS_ENV = "TEAMSYNTH_SLUGS"
REALIZABLE_LINE = "RESULT: Specification is realizable."
UNREALIZABLE_LINE = "RESULT: Specification is unrealizable."
#: how many trailing stderr lines a failure message quotes
TAIL_LINES = 5

_HOW_TO_PROVIDE = (
    "pass --slugs PATH, set the environment variable TEAMSYNTH_SLUGS=PATH, "
    "or put a `slugs` executable on PATH (or use the builtin backend)"
)


def find_slugs(slugs_path: str | None = None) -> str:
    """The slugs executable: `slugs_path`, else $TEAMSYNTH_SLUGS, else `slugs` on PATH.

    A path that is given but unusable is an error, not a reason to fall back to the next
    place: running a different binary than the one asked for would be a silent surprise.
    """
    for given, how in ((slugs_path, "--slugs"), (os.environ.get(SLUGS_ENV), SLUGS_ENV)):
        if given:
            found = shutil.which(given)
            if found is None:
                raise BackendNotFound(
                    f"{how} names '{given}', which is not an executable file; {_HOW_TO_PROVIDE}"
                )
            return found
    found = shutil.which("slugs")
    if found is None:
        raise BackendNotFound(f"no slugs binary found: {_HOW_TO_PROVIDE}")
    return found


def slugs_flags(semantics: Semantics, *, counterstrategy: bool = False) -> list[str]:
    """SLUGS options for one run: the explicit JSON strategy, or the text counterstrategy."""
    flags = ["--counterStrategy"] if counterstrategy else ["--explicitStrategy", "--jsonOutput"]
    if semantics is Semantics.ROBOTICS:
        flags.append("--sysInitRoboticsSemantics")
    return flags


def _tail(text: str, lines: int = TAIL_LINES) -> str:
    kept = [line for line in text.splitlines() if line.strip()][-lines:]
    return " | ".join(kept) if kept else "(nothing on stderr)"


def parse_verdict(stderr: str) -> Verdict:
    """REALIZABLE or UNREALIZABLE from SLUGS's RESULT line; BackendFailure unless exactly one."""
    results = [line.strip() for line in stderr.splitlines() if line.strip().startswith("RESULT:")]
    if not results:
        raise BackendFailure(
            f"slugs printed no verdict (expected '{REALIZABLE_LINE}' or '{UNREALIZABLE_LINE}' "
            f"on stderr); it said: {_tail(stderr)}"
        )
    if len(results) > 1:
        raise BackendFailure(f"slugs printed {len(results)} verdicts: {' | '.join(results)}")
    if results[0] == REALIZABLE_LINE:
        return Verdict.REALIZABLE
    if results[0] == UNREALIZABLE_LINE:
        return Verdict.UNREALIZABLE
    raise BackendFailure(
        f"unrecognised verdict line '{results[0]}'; "
        f"expected '{REALIZABLE_LINE}' or '{UNREALIZABLE_LINE}'"
    )


def parse_slugs_output(
    stdout: str, stderr: str, variables: tuple[str, ...] | None = None
) -> tuple[Verdict, Automaton | None]:
    """Verdict and strategy of a `--explicitStrategy --jsonOutput` run.

    Fails loudly (BackendFailure) on anything else: no or several verdict lines, a realizable
    verdict without a JSON automaton on stdout, output after an unrealizable verdict, or an
    automaton over other variables than `variables` (the spec's, in declaration order).
    """
    verdict = parse_verdict(stderr)
    if verdict is Verdict.UNREALIZABLE:
        if stdout.strip():
            raise BackendFailure(
                f"slugs said unrealizable but printed on stdout: {_tail(stdout, 2)}"
            )
        return verdict, None
    try:
        automaton = automaton_from_json(stdout, "<slugs stdout>")
    except AutomatonFormatError as e:
        raise BackendFailure(
            f"slugs said realizable, but its stdout is not a JSON automaton: {e}"
        ) from e
    if variables is not None and automaton.variables != variables:
        raise BackendFailure(
            f"slugs's automaton is over {list(automaton.variables)}, "
            f"but the spec declares {list(variables)}"
        )
    return verdict, automaton


@dataclass(frozen=True)
class _Run:
    stdout: str
    stderr: str
    returncode: int | None  # None: timed out
    seconds: float


def _run(argv: list[str], timeout: float | None) -> _Run:
    start = time.perf_counter()
    try:
        done = subprocess.run(argv, capture_output=True, timeout=timeout, check=False)
    except subprocess.TimeoutExpired as e:  # subprocess.run has killed the child already
        return _Run(_text(e.stdout), _text(e.stderr), None, time.perf_counter() - start)
    return _Run(
        _text(done.stdout), _text(done.stderr), done.returncode, time.perf_counter() - start
    )


def _text(data: bytes | str | None) -> str:
    if data is None:
        return ""
    return data if isinstance(data, str) else data.decode("utf-8", errors="replace")


def _check_exit(run: _Run) -> None:
    """BackendFailure unless the run exited with status 0 (SLUGS's status for both verdicts)."""
    if run.returncode == 0:
        return
    how = (
        f"was killed by signal {-run.returncode}"
        if run.returncode is not None and run.returncode < 0
        else f"exited with status {run.returncode}"
    )
    hint = ""
    if "'--explicitStrategy' is unknown" in run.stderr:
        hint = " (this slugs predates --explicitStrategy; build a current VerifiableRobotics/slugs)"
    raise BackendFailure(f"slugs {how}{hint}: {_tail(run.stderr)}")


def _log(run: _Run) -> str:
    """stderr, plus stdout when it is not the strategy (it then helps to see what was said)."""
    return f"{run.stderr}--- stdout ---\n{run.stdout}" if run.stdout.strip() else run.stderr


class SlugsBackend(CheckedBackend):
    """SLUGS as a subprocess. Both semantics; the strategy is always SLUGS's JSON automaton.

    The strategy is requested even when `options.explicit` is False: a realizable SynthResult
    must carry a strategy, and the only one SLUGS hands back in a form teamsynth reads is the
    explicit JSON automaton (`--symbolicStrategy` writes a BDD dump file instead).
    A counterstrategy is never parsed: SLUGS prints it as text, which this backend appends to
    the log after a second run with `--counterStrategy`; `counterstrategy` stays None.
    """

    name = "slugs"
    #: no extra sections: plain SLUGS stops at them ("Sorry. Didn't recognize category ...")
    capabilities = Capabilities(semantics=frozenset({Semantics.STANDARD, Semantics.ROBOTICS}))

    def decide(self, spec: Spec, options: SynthOptions) -> SynthResult:
        binary = find_slugs(options.slugs_path)
        result = partial(self._result, spec, options)
        with TemporaryDirectory(prefix="teamsynth-slugs-") as tmp:
            path = Path(tmp) / "spec.slugsin"
            path.write_text(write_slugsin(spec))
            try:
                run = _run([binary, *slugs_flags(options.semantics), str(path)], options.timeout)
            except OSError as e:
                message = f"cannot run slugs at '{binary}': {e.strerror or e}"
                return result(Verdict.BACKEND_ERROR, 0.0, message=message)
            if run.returncode is None:
                message = f"slugs did not finish within the time limit of {options.timeout:g} s"
                return result(Verdict.TIMEOUT, run.seconds, log=run.stderr, message=message)
            try:
                _check_exit(run)
                verdict, strategy = parse_slugs_output(run.stdout, run.stderr, spec.variables)
            except BackendFailure as e:
                return result(Verdict.BACKEND_ERROR, run.seconds, log=_log(run), message=e.message)
            if verdict is Verdict.UNREALIZABLE and options.counterstrategy:
                return self._with_counterstrategy(spec, options, binary, path, run)
            return result(verdict, run.seconds, log=run.stderr, strategy=strategy)

    def _with_counterstrategy(
        self, spec: Spec, options: SynthOptions, binary: str, path: Path, first: _Run
    ) -> SynthResult:
        """Unrealizable: a second run with --counterStrategy, its text kept in the log."""
        result = partial(self._result, spec, options)
        left = None if options.timeout is None else max(options.timeout - first.seconds, 0.001)
        argv = [binary, *slugs_flags(options.semantics, counterstrategy=True), str(path)]
        try:
            run = _run(argv, left)
        except OSError as e:
            run = _Run("", f"cannot run slugs at '{binary}': {e.strerror or e}\n", 1, 0.0)
        seconds = first.seconds + run.seconds
        log = f"{first.stderr}--- slugs --counterStrategy ---\n{run.stderr}{run.stdout}"
        try:
            if run.returncode is None:
                raise BackendFailure("it timed out")
            _check_exit(run)
            again = parse_verdict(run.stderr)
        except BackendFailure as e:  # the verdict stands; only the counterstrategy is missing
            message = f"unrealizable; the --counterStrategy run failed: {e.message}"
            return result(Verdict.UNREALIZABLE, seconds, log=log, message=message)
        if again is not Verdict.UNREALIZABLE:
            message = "slugs's --counterStrategy run contradicts its unrealizable verdict"
            return result(Verdict.BACKEND_ERROR, seconds, log=log, message=message)
        message = (
            "unrealizable; slugs prints its counterstrategy as text, which teamsynth does not "
            "read: it is in the log (the builtin backend returns a counterstrategy automaton)"
        )
        return result(Verdict.UNREALIZABLE, seconds, log=log, message=message)

    def _result(
        self,
        spec: Spec,
        options: SynthOptions,
        verdict: Verdict,
        seconds: float,
        *,
        log: str = "",
        message: str = "",
        strategy: Automaton | None = None,
    ) -> SynthResult:
        return SynthResult(
            verdict=verdict,
            backend=self.name,
            semantics=options.semantics,
            sizes=Sizes(
                variables=len(spec.inputs) + len(spec.outputs),
                strategy_nodes=None if strategy is None else len(strategy.nodes),
            ),
            timings=Timings(realizability_s=seconds),
            strategy=strategy,
            log=log,
            message=message,
        )
