"""The slugs backend's parsers on what the real SLUGS printed (../shared/corpus/slugs-transcripts).

The transcripts hold SLUGS's exit status, stdout and stderr for the small corpus specs under
six option sets (see their README). Here: every verdict line parses to SLUGS's verdict in
verdicts.tsv; the refused option combination fails loudly; every JSON strategy parses, passes
the verifier, and is node for node the builtin engine's own (SLUGS's extraction is
deterministic and the builtin's mimics it: same node numbering, ranks, states, successor
order); and the backend itself, run against a binary that replays a transcript, gives the
same results. The JSON *text* differs only in layout (SLUGS writes tabs and blank lines,
teamsynth one node per line plus its own "teamsynth" key), so structure, not bytes, is
compared.
"""

from __future__ import annotations

import csv
import shlex
import sys
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import pytest

from support.corpus import CORPUS, TRANSCRIPTS, corpus_cases, corpus_rows, require_corpus
from teamsynth.errors import BackendFailure
from teamsynth.slugs.automaton import Automaton
from teamsynth.slugs.load import load_spec
from teamsynth.slugs.slugsin import Spec
from teamsynth.synth.builtin import BuiltinBackend
from teamsynth.synth.result import Semantics, SynthOptions, Verdict
from teamsynth.synth.slugs_backend import SlugsBackend, parse_slugs_output, parse_verdict
from teamsynth.synth.verify import verify

ROBOTICS_FLAG = "--sysInitRoboticsSemantics"
REFUSED = "Error: the chosen option combination is not permissible."


@dataclass(frozen=True)
class Transcript:
    spec_file: str
    options: frozenset[str]
    exit: int
    stdout_file: str
    stderr_file: str

    @property
    def semantics(self) -> Semantics:
        return Semantics.ROBOTICS if ROBOTICS_FLAG in self.options else Semantics.STANDARD

    @property
    def stdout(self) -> str:
        return (TRANSCRIPTS / self.stdout_file).read_text()

    @property
    def stderr(self) -> str:
        return (TRANSCRIPTS / self.stderr_file).read_text()

    @property
    def complete(self) -> bool:
        """False where SLUGS's output was left out of the corpus (over 1 MB)."""
        return all((TRANSCRIPTS / f).exists() for f in (self.stdout_file, self.stderr_file))

    def __str__(self) -> str:
        return f"{self.spec_file} {' '.join(sorted(self.options)) or '(none)'}"


def transcripts() -> list[Transcript]:
    index = TRANSCRIPTS / "index.tsv"
    if not index.exists():
        return []
    with index.open() as f:
        rows = [
            Transcript(
                r["spec"],
                frozenset(r["options"].split()) - {"(none)"},
                int(r["exit"]),
                r["stdout"],
                r["stderr"],
            )
            for r in csv.DictReader(f, delimiter="\t")
        ]
    return [t for t in rows if t.complete]


TRANSCRIPTS_ = transcripts()
ANSWERED = [t for t in TRANSCRIPTS_ if t.exit == 0]
REFUSED_RUNS = [t for t in TRANSCRIPTS_ if t.exit != 0]
EXPLICIT = [t for t in ANSWERED if "--explicitStrategy" in t.options]


@cache
def spec(name: str) -> Spec:
    return load_spec(sorted(CORPUS.glob(f"*/{name}"))[0])


@cache
def slugs_verdicts() -> dict[tuple[str, Semantics], Verdict]:
    rows = [r for r in corpus_rows() if r.verdict != "unknown"]
    return {(r.file, Semantics(r.semantics)): Verdict(r.verdict) for r in rows}


@pytest.fixture(autouse=True)
def _transcripts() -> None:
    """Every test here reads them: skip without them, or fail where the corpus is required."""
    require_corpus(TRANSCRIPTS)


def nodes_of(a: Automaton) -> list[tuple[int, tuple[int, ...], tuple[int, ...]]]:
    return [(n.rank, n.state, n.trans) for n in a.nodes]


def test_the_transcripts_are_here_with_all_six_option_sets():
    option_sets = {t.options for t in transcripts()}
    assert len(option_sets) == 6, option_sets
    assert len({t.spec_file for t in TRANSCRIPTS_}) >= 30
    assert EXPLICIT and REFUSED_RUNS


@pytest.mark.parametrize("t", corpus_cases(ANSWERED), ids=str)
def test_every_verdict_line_slugs_printed_parses_to_its_verdict(t):
    got = parse_verdict(t.stderr)
    # --counterStrategy decides standard realizability, whatever it prints
    want = slugs_verdicts().get((t.spec_file, t.semantics))
    if want is not None:
        assert got is want, t
    # the strategy or counterstrategy goes to stdout exactly for its own verdict
    if "--explicitStrategy" in t.options:
        assert bool(t.stdout.strip()) == (got is Verdict.REALIZABLE), t
    if "--counterStrategy" in t.options:
        assert bool(t.stdout.strip()) == (got is Verdict.UNREALIZABLE), t
        assert got is Verdict.REALIZABLE or t.stdout.startswith("State 0 with rank "), t


@pytest.mark.parametrize("t", corpus_cases(REFUSED_RUNS), ids=str)
def test_a_refused_option_combination_is_a_loud_failure_quoting_slugs(t):
    assert t.options == {"--counterStrategy", "--jsonOutput"} and t.exit == 1
    with pytest.raises(BackendFailure) as caught:
        parse_verdict(t.stderr)
    assert REFUSED in caught.value.message


@pytest.mark.parametrize("t", corpus_cases(EXPLICIT), ids=str)
def test_slugs_json_strategies_parse_and_pass_the_verifier(t):
    s = spec(t.spec_file)
    verdict, strategy = parse_slugs_output(t.stdout, t.stderr, s.variables)
    if verdict is Verdict.UNREALIZABLE:
        assert strategy is None
        return
    report = verify(s, strategy, t.semantics)
    assert report.ok, f"{t}: {report.summary()}\n" + "\n".join(map(str, report.problems))
    assert report.initial_inferred  # SLUGS's files do not record their initial nodes


@pytest.mark.parametrize("t", corpus_cases(EXPLICIT), ids=str)
def test_the_builtin_strategy_is_slugs_strategy_node_for_node(t):
    s = spec(t.spec_file)
    verdict, theirs = parse_slugs_output(t.stdout, t.stderr, s.variables)
    ours = BuiltinBackend().solve(s, SynthOptions(semantics=t.semantics))
    assert ours.verdict is verdict, t
    if theirs is None:
        return
    assert ours.strategy.variables == theirs.variables
    assert nodes_of(ours.strategy) == nodes_of(theirs), t
    assert verify(s, ours.strategy, t.semantics).ok


# --- the backend end to end, against a binary that replays a transcript ---------------------

REPLAY = """
import csv, sys
from pathlib import Path
transcripts, spec_file = Path(sys.argv[1]), sys.argv[2]
options = frozenset(a for a in sys.argv[3:] if a.startswith("--"))
for row in csv.DictReader((transcripts / "index.tsv").open(), delimiter="\\t"):
    if row["spec"] == spec_file and frozenset(row["options"].split()) - {"(none)"} == options:
        sys.stdout.write((transcripts / row["stdout"]).read_text())
        sys.stderr.write((transcripts / row["stderr"]).read_text())
        sys.exit(int(row["exit"]))
sys.stderr.write(f"replay: no transcript of {spec_file} under {sorted(options)}\\n")
sys.exit(3)
"""


@pytest.fixture(scope="module")
def replay_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    directory = tmp_path_factory.mktemp("replay")
    (directory / "replay.py").write_text(REPLAY)
    return directory


def replaying(directory: Path, spec_file: str) -> str:
    """A `slugs` executable that prints what the real one printed for `spec_file`."""
    path = directory / f"slugs-{spec_file}"
    args = " ".join(map(shlex.quote, (sys.executable, str(directory / "replay.py"))))
    path.write_text(f'#!/bin/sh\nexec {args} {shlex.quote(str(TRANSCRIPTS))} '
                    f'{shlex.quote(spec_file)} "$@"\n')  # fmt: skip
    path.chmod(0o755)
    return str(path)


@pytest.mark.parametrize("t", corpus_cases(EXPLICIT), ids=str)
def test_the_backend_on_real_slugs_output_gives_slugs_verdict_and_strategy(t, replay_dir):
    s = spec(t.spec_file)
    # ask for SLUGS's counterstrategy only where its transcript is kept (standard semantics,
    # under 1 MB)
    counter = t.semantics is Semantics.STANDARD and any(
        u.spec_file == t.spec_file and u.options == {"--counterStrategy"} for u in ANSWERED
    )
    options = SynthOptions(
        semantics=t.semantics,
        counterstrategy=counter,
        slugs_path=replaying(replay_dir, t.spec_file),
    )
    result = SlugsBackend().solve(s, options)
    verdict, strategy = parse_slugs_output(t.stdout, t.stderr, s.variables)
    assert result.verdict is verdict, f"{t}: {result.message}"
    if strategy is not None:
        assert nodes_of(result.strategy) == nodes_of(strategy)
    elif counter:
        assert "--- slugs --counterStrategy ---" in result.log
        assert "State 0 with rank" in result.log
        assert "in the log" in result.message, result.message
