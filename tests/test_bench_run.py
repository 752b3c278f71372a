"""The bench you can read: figures under one folder, SLUGS side by side through the fake slugs
binary, the scale part's runs and targets, and the picture."""

from __future__ import annotations

import importlib
import json
import os
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "bench"
sys.path.insert(0, str(BENCH))
bench_run = importlib.import_module("run")
scale = importlib.import_module("scale")
plot = importlib.import_module("plot")

#: the system copies the input: it wins iff the environment raises `a` infinitely often,
#: which it need not do
COPY = "[INPUT]\na\n\n[OUTPUT]\nb\n\n[SYS_TRANS]\n! ^ b' a'\n\n[SYS_LIVENESS]\nb'\n"
#: the system sets `b` as it likes
FREE = "[INPUT]\na\n\n[OUTPUT]\nb\n\n[SYS_LIVENESS]\nb'\n"
TSV_HEADER = "file\tsemantics\tverdict\tslugs_check_cpu_s\tslugs_explicit_cpu_s\n"


@pytest.fixture
def corpus(tmp_path: Path) -> Path:
    root = tmp_path / "corpus"
    (root / "tiny").mkdir(parents=True)
    (root / "tiny" / "copy.slugsin").write_text(COPY)
    (root / "tiny" / "free.slugsin").write_text(FREE)
    (root / "verdicts.tsv").write_text(
        TSV_HEADER
        + "copy.slugsin\tstandard\tunrealizable\t1.5\t\n"
        + "free.slugsin\tstandard\trealizable\t2.5\t4\n"
    )
    return root


def _bench(corpus: Path, out: Path, *extra: str) -> int:
    args = ["--corpus", str(corpus), "--no-grid", "--no-scale", "--out-dir", str(out)]
    return bench_run.main([*args, "--repeat", "1", *extra])


def _specs(out: Path) -> dict[str, dict]:
    data = json.loads((out / "bench.json").read_text())
    return {row["spec"]: row for row in data["specs"]}


def test_slugs_runs_side_by_side_when_teamsynth_slugs_names_a_binary(
    corpus: Path, fake_slugs: Path, tmp_path: Path, monkeypatch, capsys
) -> None:
    monkeypatch.setenv("TEAMSYNTH_SLUGS", str(fake_slugs))
    out = tmp_path / "out"
    assert _bench(corpus, out) == 0
    stdout = capsys.readouterr().out
    assert "run side by side" in stdout and "measured" in stdout
    data = json.loads((out / "bench.json").read_text())
    assert data["slugs_source"] == "measured" and data["slugs_binary"] == str(fake_slugs)
    specs = _specs(out)
    for name, verdict in (("copy.slugsin", "unrealizable"), ("free.slugsin", "realizable")):
        row = specs[name]
        assert row["slugs_source"] == "measured"
        assert row["slugs_verdict"] == verdict and row["verdict_check"] == "match"
        measured = float(row["slugs_check_cpu_s"])
        assert measured > 0 and measured not in (1.5, 2.5), "the fake's own CPU time, not the tsv's"
        ratio = float(row["check_ratio"])  # against the CSV's CPU s, rounded to 1 ms
        assert ratio == pytest.approx(measured / float(row["check_cpu_s"]), rel=0.2)
    # extraction ran for the realizable spec, and SLUGS's extraction beside it
    free = specs["free.slugsin"]
    assert free["explicit_status"] == "ok"
    assert free["slugs_explicit_cpu_s"] and float(free["slugs_explicit_cpu_s"]) != 4.0


def test_without_a_binary_the_bench_says_it_uses_verdicts_tsv(
    corpus: Path, tmp_path: Path, monkeypatch, capsys
) -> None:
    monkeypatch.delenv("TEAMSYNTH_SLUGS", raising=False)
    out = tmp_path / "out"
    assert _bench(corpus, out, "--no-explicit") == 0
    stdout = capsys.readouterr().out
    assert "verdicts.tsv" in stdout and "not in this run" in stdout
    specs = _specs(out)
    assert specs["free.slugsin"]["slugs_check_cpu_s"] == "2.5"
    assert specs["free.slugsin"]["slugs_source"] == "verdicts.tsv"
    # CSV beside the JSON, with the old columns first, and the picture
    header = (out / "bench.csv").read_text().splitlines()[0].split(",")
    assert header[: len(bench_run.CSV_FIELDS) - 1] == bench_run.CSV_FIELDS[:-1]
    assert (out / "bench.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # the machine's pace beside the figures, at the start and at the end (bench/pace.py)
    paced = json.loads((out / "bench.json").read_text())["pace_s"]
    assert paced["start"] > 0 and paced["end"] > 0
    assert f"took {paced['start']:.3f} s at the start, {paced['end']:.3f} s at the end" in stdout


def test_a_verdict_that_differs_from_slugs_fails_the_bench(
    corpus: Path, tmp_path: Path, monkeypatch
) -> None:
    monkeypatch.delenv("TEAMSYNTH_SLUGS", raising=False)
    tsv = corpus / "verdicts.tsv"
    tsv.write_text(tsv.read_text().replace("free.slugsin\tstandard\trealizable", "free.slugsin"
                                           "\tstandard\tunrealizable"))  # fmt: skip
    assert _bench(corpus, tmp_path / "out", "--no-explicit", "--no-plot") == 1
    assert _specs(tmp_path / "out")["free.slugsin"]["verdict_check"] == "MISMATCH"


def test_a_slugs_path_that_is_no_binary_is_one_error_line(
    corpus: Path, tmp_path: Path, monkeypatch, capsys
) -> None:
    monkeypatch.setenv("TEAMSYNTH_SLUGS", str(tmp_path / "nowhere" / "slugs"))
    assert _bench(corpus, tmp_path / "out") == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "not an executable file" in err


@pytest.mark.parametrize(
    ("slugs_s", "ratio", "expected"),
    [(0.5, 1.0, ""), (2.0, 3.5, "met"), (2.0, 2.9, "missed"), (20.0, 9.0, "missed"),
     (20.0, 11.0, "met")],
)  # fmt: skip
def test_the_issue_asks_3x_from_1_s_and_10x_above_10_s(
    slugs_s: float, ratio: float, expected: str
) -> None:
    case = bench_run.Case("corpus", "x", Path("x"), "slugsin",
                          bench_run.Slugs("realizable", slugs_s, False, None))  # fmt: skip
    ours = bench_run.Measure("ok", "realizable", 1, cpu_s=slugs_s / ratio)
    assert bench_run.target(bench_run.Row(case, check=ours)) == expected


# --- the scale part ----------------------------------------------------------------------------


def _run(syntheses: list[tuple[str, float]], status: str = "ok") -> scale.ScaleRun:
    lines = [{"agent": a, "time_s": t} for a, t in syntheses]
    return scale.ScaleRun(status, "completed", 2.0, 100.0, 1.5, 30, lines)


def test_each_agents_first_synthesis_is_apart_from_its_resyntheses() -> None:
    f = _run([("quad", 0.5), ("digit", 0.9), ("quad", 0.01), ("digit", 0.03), ("quad", 0.02)])
    figures = f.figures()
    assert figures["syntheses"] == 5 and figures["resyntheses"] == 3
    assert figures["first_max_s"] == 0.9
    assert figures["resynthesis_median_s"] == 0.02 and figures["resynthesis_max_s"] == 0.03
    assert figures["synthesis_max_s"] == 0.9


def test_a_figure_from_a_run_cut_short_is_only_a_lower_bound() -> None:
    t = scale.Target("resynthesis_max_s", 2.0, "max < 2 s")
    assert scale.judge(t, 1.0, complete=True) == "met"
    assert scale.judge(t, 3.0, complete=True) == "MISSED"
    assert scale.judge(t, 1.0, complete=False) == "undecided"
    assert scale.judge(t, 3.0, complete=False) == "MISSED"
    assert scale.judge(t, None, complete=False) == "undecided"


def test_worker_lines_survive_a_run_that_was_killed() -> None:
    out = '{"type": "synthesis", "agent": "a", "time_s": 0.1}\nnoise\n'
    syntheses, end = scale.parse_worker_output(out)
    assert [s["agent"] for s in syntheses] == ["a"] and end is None


def test_a_case_study_runs_in_a_fresh_process_with_its_figures(tmp_path: Path) -> None:
    door = scale.ScaleCase("door", path=BENCH.parent / "scenarios" / "door.yaml",
                           limit_s=120, targets=scale.STUDY)  # fmt: skip
    result = scale.measure_case(door, tmp_path, 1, 1.0, lambda _: None)
    assert result.status == "ok" and result.outcome == "completed", result.message
    f = result.figures
    assert f["syntheses"] >= 4 and f["resyntheses"] == f["syntheses"] - 2  # two agents
    assert f["maxrss_mib"] > 10 and f["wall_s"] > f["run_s"] > 0
    assert result.verdicts["median resynthesis < 20 ms"][0] in ("met", "MISSED")


def test_a_run_past_its_limit_is_a_timeout_not_a_failure(tmp_path: Path) -> None:
    case = scale.ScaleCase("15x15", (15, 15, 4, 0, False), limit_s=0.2, targets=scale.RESYNTH_25)
    result = scale.measure_case(case, tmp_path, 3, 1.0, lambda _: None)
    assert result.status == "timeout" and result.runs == 1
    # killed at 0.2 s: the whole run took longer, which says nothing about 5 s
    verdict, wall = result.verdicts["whole run < 5 s"]
    assert verdict == "undecided" and 0.2 <= wall < 5
    assert (tmp_path / "scale_15x15_4a_rooms_s0.yaml").exists()


def test_the_picture_is_drawn_with_or_without_figures(tmp_path: Path) -> None:
    plot.draw(tmp_path / "empty.png", [], [])
    specs = [{"suite": "corpus", "spec": "a.slugsin", "check_ratio": "12.5",
              "slugs_check_cpu_s": "20"},
             {"suite": "corpus", "spec": "b.slugsin", "check_ratio": ">=3.1",
              "slugs_check_cpu_s": ">108"}]  # fmt: skip
    runs = [{"case": "25x25", "status": "ok", "resynthesis_median_s": 0.04,
             "resynthesis_max_s": 0.5, "first_max_s": 1.0,
             "targets": [{"metric": "resynthesis_max_s", "limit": 0.3, "verdict": "MISSED"}]},
            {"case": "64x64", "status": "timeout", "targets": []}]  # fmt: skip
    plot.draw(tmp_path / "full.png", specs, runs)
    for name in ("empty.png", "full.png"):
        assert (tmp_path / name).read_bytes()[:4] == b"\x89PNG"
    assert os.path.getsize(tmp_path / "full.png") > os.path.getsize(tmp_path / "empty.png")
