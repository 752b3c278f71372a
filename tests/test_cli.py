"""The `teamsynth` command line: help, exit codes, one-line errors, JSON, files, colour."""

from __future__ import annotations

import json
import logging
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from cogapp import Cog

from support.cli_run import assert_one_error_line, run
from teamsynth.cli import main
from teamsynth.cli.reference import command_paths, help_pages
from teamsynth.scenario.load import load_scenario
from teamsynth.slugs.automaton import automaton_from_json
from teamsynth.slugs.slugsin import parse_slugsin
from teamsynth.synth.team import compile_team

ROOT = Path(__file__).parents[1]
CORRIDOR = ROOT / "examples" / "corridor.structuredslugs"
DOOR = ROOT / "scenarios" / "door.yaml"
README = ROOT / "README.md"
COMMANDS = sorted(main.commands)
COMMAND_PATHS = command_paths()

#: the system must keep x once it has it: realizable with a 2-node strategy
KEEP_X = "[INPUT]\na\n\n[OUTPUT]\nx\n\n[SYS_INIT]\nx\n\n[SYS_TRANS]\nx'\n\n[SYS_LIVENESS]\nx\n"
#: SYS_TRANS allows no move while the environment (no ENV_TRANS: TRUE) always has one
NO_MOVE = "[INPUT]\na\n\n[OUTPUT]\nx\n\n[SYS_TRANS]\n0\n"
#: line 9, column 4: `&` lacks its second operand
SYNTAX_ERROR = "[INPUT]\na\n\n[OUTPUT]\nx\n\n[SYS_TRANS]\n# the next line is cut short\n& x\n"

ANSI = re.compile(r"\x1b\[")
SUMMARY_KEYS = {"verdict", "variables", "winning_bdd_nodes", "strategy_nodes", "realizability_s"}


@pytest.fixture
def spec_file(tmp_path):
    def write(text: str, name: str = "spec.slugsin") -> Path:
        path = tmp_path / name
        path.write_text(text)
        return path

    return write


@pytest.fixture(scope="module")
def corridor_strategy(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("corridor") / "corridor.json"
    result = run("synthesize", CORRIDOR, "-o", path, "-q")
    assert result.exit_code == 0, result.output
    return path


# --- help and README ------------------------------------------------------------------------


@pytest.mark.parametrize("path", COMMAND_PATHS, ids=" ".join)
def test_every_command_and_subcommand_has_help_with_an_example(path):
    result = run(*path, "--help")
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith(f"Usage: main {' '.join(path)} ")
    examples = [line for line in result.stdout.splitlines() if "Example:" in line]
    assert examples, f"`teamsynth {' '.join(path)} --help` has no 'Example:' line"
    assert any(f"teamsynth {' '.join(path)}" in line for line in examples), examples


def test_the_walk_reaches_the_subcommands_of_a_group():
    assert ("trace", "diff") in COMMAND_PATHS
    assert ("synthesize",) in COMMAND_PATHS


@pytest.mark.parametrize("path", COMMAND_PATHS, ids=" ".join)
def test_every_command_appears_in_the_readme_prose(path):
    # outside the generated reference, which names every command whatever the prose says
    readme = README.read_text()
    prose = readme[: readme.index("### Command reference")]
    command = f"teamsynth {' '.join(path)}"
    assert command in prose, f"README.md never shows `{command}` outside the reference"


def test_the_readme_command_reference_is_what_help_says_now(capsys):
    status = Cog().main(["cog", "--check", str(README)])
    assert status == 0, capsys.readouterr().out + "\nrun `cog -r README.md`"


def test_the_reference_has_every_help_page_and_no_machine_s_memory_figure():
    reference = README.read_text().split("### Command reference", 1)[1]
    for command, text in help_pages():
        assert f"#### `{command} --help`" in reference
        assert text in reference
    assert not re.search(r"here\s+\d+\s+MiB", "".join(text for _, text in help_pages()))


def test_the_group_help_lists_every_command_and_version_is_printed():
    result = run("--help")
    assert result.exit_code == 0
    for command in COMMANDS:
        assert command in result.stdout
    assert "--debug" in result.stdout
    version = run("--version")
    assert version.exit_code == 0
    assert version.stdout.startswith("teamsynth, version ")


# --- synthesize: verdicts and exit codes ----------------------------------------------------


def test_synthesize_exits_0_for_a_realizable_spec():
    result = run("synthesize", CORRIDOR)
    assert result.exit_code == 0, result.output
    assert re.search(r"verdict\s+realizable", result.stdout)


def test_synthesize_exits_1_for_an_unrealizable_spec(spec_file):
    result = run("synthesize", spec_file(NO_MOVE))
    assert result.exit_code == 1, result.output
    assert re.search(r"verdict\s+unrealizable", result.stdout)
    assert "Traceback" not in result.output


def test_synthesize_of_a_missing_file_is_one_error_line_and_exit_2(tmp_path):
    missing = tmp_path / "absent.slugsin"
    result = run("synthesize", missing)
    assert_one_error_line(result, re.escape(f"error: {missing}: cannot read file: ") + ".+")


def test_synthesize_of_a_slugsin_syntax_error_reports_file_line_col(spec_file):
    path = spec_file(SYNTAX_ERROR)
    result = run("synthesize", path)
    assert_one_error_line(
        result, re.escape(f"error: {path}:9:4: premature end of formula: expected a formula")
    )


def test_synthesize_of_a_structured_slugs_syntax_error_reports_file_line_col(spec_file):
    path = spec_file("[INPUT]\nd\n\n[OUTPUT]\ny\n\n[SYS_TRANS]\ny = = d\n", "bad.structuredslugs")
    result = run("synthesize", path)
    assert_one_error_line(result, re.escape(f"error: {path}:8:5: ") + ".+")


def test_synthesize_json_prints_exactly_one_object_with_the_summary_keys(spec_file):
    for text, verdict, code in ((KEEP_X, "realizable", 0), (NO_MOVE, "unrealizable", 1)):
        result = run("synthesize", spec_file(text), "--json")
        assert result.exit_code == code, result.output
        lines = result.stdout.splitlines()
        assert len(lines) == 1, result.stdout
        doc = json.loads(lines[0])
        assert isinstance(doc, dict)
        assert SUMMARY_KEYS <= doc.keys()
        assert doc["verdict"] == verdict
        assert doc["variables"] == 2
        assert isinstance(doc["realizability_s"], float)
        assert (doc["strategy_nodes"] is None) is (verdict == "unrealizable")


def test_synthesize_json_on_bad_input_prints_no_json(spec_file):
    result = run("synthesize", spec_file(SYNTAX_ERROR), "--json")
    assert_one_error_line(result, r"error: .+:9:4: .+")


def test_check_only_decides_without_building_a_strategy(spec_file):
    result = run("synthesize", spec_file(KEEP_X), "--check-only", "--json")
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert doc["verdict"] == "realizable"
    assert doc["strategy_nodes"] is None


def test_check_only_with_output_is_a_usage_error(spec_file, tmp_path):
    out = tmp_path / "x.json"
    result = run("synthesize", spec_file(KEEP_X), "--check-only", "-o", out)
    assert result.exit_code == 2
    assert "--check-only" in result.stderr
    assert "Usage:" in result.stderr
    assert not out.exists()


# --- synthesize -o, verify ------------------------------------------------------------------


def test_synthesize_writes_a_strategy_that_verify_accepts(corridor_strategy):
    a = automaton_from_json(corridor_strategy.read_text(), str(corridor_strategy))
    assert a.variables[0] == "door_open"
    assert a.initial is not None and a.initial >= 1
    result = run("verify", CORRIDOR, corridor_strategy)
    assert result.exit_code == 0, result.output
    assert "accepted" in result.stdout
    as_json = run("verify", CORRIDOR, corridor_strategy, "--json")
    assert as_json.exit_code == 0
    assert json.loads(as_json.stdout) == {"ok": True, "semantics": "standard", "problems": []}


def test_synthesize_reports_where_it_wrote_the_strategy(spec_file, tmp_path):
    out = tmp_path / "sub" / "keep.json"
    result = run("synthesize", spec_file(KEEP_X), "-o", out, "--json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["strategy"] == str(out)
    assert len(automaton_from_json(out.read_text()).nodes) == 2


def _pos(a_doc: dict, state: list[int]) -> int:
    bits = [i for i, v in enumerate(a_doc["variables"]) if v.startswith("pos@")]
    return sum(state[i] << k for k, i in enumerate(bits))


def _set_pos(a_doc: dict, state: list[int], value: int) -> None:
    bits = [i for i, v in enumerate(a_doc["variables"]) if v.startswith("pos@")]
    for k, i in enumerate(bits):
        state[i] = (value >> k) & 1


def test_verify_rejects_a_hand_broken_automaton_and_names_the_node(corridor_strategy, tmp_path):
    doc = json.loads(corridor_strategy.read_text())
    nodes = doc["nodes"]
    initial = doc["teamsynth"]["initial_nodes"]
    # a non-initial node j and a predecessor u: make the robot jump 5 cells on u -> j
    u, j = next((int(u), t) for u, n in nodes.items() for t in n["trans"] if t >= initial)
    target = nodes[str(j)]["state"]
    _set_pos(doc, target, (_pos(doc, nodes[str(u)]["state"]) + 5) % 10)
    broken = tmp_path / "broken.json"
    broken.write_text(json.dumps(doc))

    result = run("verify", CORRIDOR, broken)
    assert result.exit_code == 1, result.output
    assert "Traceback" not in result.output
    lines = [line for line in result.stderr.splitlines() if "SYS_TRANS" in line]
    assert any(f"node {u}:" in line and f"node {j}" in line for line in lines), result.stderr
    assert all(line.startswith(f"{broken}: ") for line in result.stderr.splitlines())
    assert "rejected" in result.stderr.splitlines()[-1]


def test_verify_of_a_file_that_is_not_json_is_one_error_line(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"variables": [],\n "nodes": {,}}')
    result = run("verify", CORRIDOR, bad)
    assert_one_error_line(result, re.escape(f"error: {bad}:2:") + r"\d+: not JSON: .+")


# --- compile --------------------------------------------------------------------------------


def test_compile_prints_slugsin_and_writes_the_same_text_with_o(tmp_path):
    printed = run("compile", CORRIDOR)
    assert printed.exit_code == 0, printed.output
    spec = parse_slugsin(printed.stdout, "<compiled>")
    assert spec.inputs == ("door_open",)
    assert spec.outputs[0].startswith("pos@")
    assert len(spec.sys_liveness) == 2

    out = tmp_path / "corridor.slugsin"
    written = run("compile", CORRIDOR, "-o", out)
    assert written.exit_code == 0, written.output
    assert written.stdout == ""
    assert out.read_text() == printed.stdout


def test_compile_of_a_missing_file_is_one_error_line(tmp_path):
    result = run("compile", tmp_path / "absent.structuredslugs")
    assert_one_error_line(result, r"error: .*absent\.structuredslugs: cannot read file: .+")


# --- compile, check and synthesize a scenario ----------------------------------------------


def test_compile_a_scenario_into_a_folder_writes_one_spec_per_agent(tmp_path):
    # what `make specs` runs for every scenario
    out = tmp_path / "compiled" / "door"
    result = run("compile", DOOR, "-o", out)
    assert result.exit_code == 0, result.output
    assert result.stdout == ""
    names = sorted(p.name for p in out.iterdir())
    assert names == ["digit.structuredslugs", "quad.structuredslugs"]
    for agent, text in compile_team(load_scenario(DOOR)).items():
        written = (out / f"{agent}.structuredslugs").read_text()
        assert written == text
        assert written.startswith(f"# teamsynth: agent '{agent}' of scenario 'door'")


def test_compile_a_scenario_without_a_folder_is_a_usage_error():
    result = run("compile", DOOR)
    assert result.exit_code == 2
    assert "give -o FOLDER" in result.stderr


def test_check_prints_the_warnings_on_stderr_and_valid_on_stdout():
    result = run("check", DOOR)
    assert result.exit_code == 0, result.output
    assert result.stdout == f"{DOOR}: valid (1 warning)\n"
    warnings = result.stderr.splitlines()
    assert len(warnings) == 1
    assert all(w.startswith(f"warning: {DOOR}:") for w in warnings)
    assert any("capability 'grab' of agent 'digit'" in w for w in warnings)


def test_check_of_an_invalid_scenario_is_one_error_line_at_its_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(DOOR.read_text().replace("start: 14", "start: 0"))  # 0 is a wall
    result = run("check", bad)
    assert_one_error_line(result, re.escape(f"error: {bad}:") + r"\d+:\d+: .*\b0\b.*")


@pytest.mark.parametrize("row, start", [(".", 0), ("#.", 1)], ids=["1x1", "one free cell"])
def test_a_grid_with_one_free_cell_is_rejected_with_a_clear_message(tmp_path, row, start):
    # it used to pass check, and simulate then failed: no automaton carries a cell variable
    # of zero bits, so no node matched the agent's state
    one = tmp_path / "one.yaml"
    one.write_text(
        f"name: one\ngrid:\n  map: |\n    {row}\nobstacle_types: {{}}\nagents:\n"
        f"  quad: {{capabilities: [fly], motion: omni, start: {start}, stay: true}}\n"
    )
    for command in ("check", "simulate"):
        result = run(command, one)
        pattern = re.escape(f"error: {one}:") + r"\d+:\d+: grid map has 1 free cells; .+"
        assert_one_error_line(result, pattern)


def test_synthesize_a_scenario_writes_every_agent_s_files_and_verify_accepts_them(tmp_path):
    out = tmp_path / "door"
    result = run("synthesize", DOOR, "-o", out, "--json")
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert doc["scenario"] == "door"
    assert [row["agent"] for row in doc["agents"]] == ["quad", "digit"]
    for row in doc["agents"]:
        assert row["verdict"] == "realizable"
        assert row["strategy_nodes"] > 0
        spec, slugsin, strategy = (Path(f) for f in row["files"])
        assert [spec.suffix, slugsin.suffix, strategy.suffix] == [
            ".structuredslugs",
            ".slugsin",
            ".json",
        ]
        assert row["spec"] == str(spec)
        verified = run("verify", spec, strategy)
        assert verified.exit_code == 0, verified.output
        assert parse_slugsin(slugsin.read_text(), str(slugsin)).outputs


def test_synthesize_a_scenario_prints_a_table_naming_the_folder(tmp_path):
    out = tmp_path / "door"
    result = run("synthesize", DOOR, "-o", out)
    assert result.exit_code == 0, result.output
    assert re.search(r"quad\s+│ realizable", result.stdout)
    assert re.search(r"digit\s+│ realizable", result.stdout)
    assert f"files in {out}" in result.stdout.replace("\n", "")


# --- synthesize --counterstrategy (builtin) -------------------------------------------------


def test_builtin_counterstrategy_is_written_when_unrealizable(spec_file, tmp_path):
    env = tmp_path / "env.json"
    result = run("synthesize", spec_file(NO_MOVE), "--counterstrategy", env, "--json")
    assert result.exit_code == 1, result.output
    doc = json.loads(result.stdout)
    assert doc["verdict"] == "unrealizable"
    assert doc["counterstrategy"] == str(env)
    written = json.loads(env.read_text())
    assert written["teamsynth"]["kind"] == "counterstrategy"
    assert written["variables"] == ["a", "x"]
    assert automaton_from_json(env.read_text(), str(env)).nodes


def test_builtin_counterstrategy_of_a_realizable_spec_writes_nothing(spec_file, tmp_path):
    env = tmp_path / "env.json"
    result = run("synthesize", spec_file(KEEP_X), "--counterstrategy", env, "--json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["message"] == "realizable: no counterstrategy to write"
    assert not env.exists()


def test_counterstrategy_of_a_scenario_is_a_usage_error(tmp_path):
    result = run("synthesize", DOOR, "--counterstrategy", tmp_path / "env.json")
    assert result.exit_code == 2
    assert "--counterstrategy takes a single spec" in result.stderr


# --- specs without variables ----------------------------------------------------------------


@pytest.mark.parametrize(
    "text, code", [("[SYS_TRANS]\n1\n", 0), ("[SYS_INIT]\n0\n", 1)], ids=["win", "lose"]
)
def test_a_spec_without_variables_is_solved_without_dd_warnings(
    spec_file, tmp_path, caplog, text, code
):
    # dd logged "Call to `BDD.let` with no effect" for each renaming of no variables
    result = run("synthesize", spec_file(text), "--counterstrategy", tmp_path / "env.json")
    assert result.exit_code == code, result.output
    assert re.search(r"variables\s+0\b", result.stdout)
    assert [r.getMessage() for r in caplog.records if r.levelno >= logging.WARNING] == []
    assert result.stderr == ""


# --- output files that cannot be written ----------------------------------------------------


def test_output_into_a_directory_that_cannot_exist_is_exit_2(spec_file, tmp_path):
    blocker = tmp_path / "not-a-directory"
    blocker.write_text("a file\n")
    out = blocker / "strategy.json"
    result = run("synthesize", spec_file(KEEP_X), "-o", out)
    assert_one_error_line(result, re.escape(f"error: {out}: cannot write file: ") + ".+")
    assert blocker.read_text() == "a file\n"


def test_a_failed_write_leaves_no_partial_file(spec_file, tmp_path, monkeypatch):
    outdir = tmp_path / "out"
    outdir.mkdir()

    def refuse(src, dst):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(os, "replace", refuse)
    result = run("synthesize", spec_file(KEEP_X), "-o", outdir / "keep.json")
    assert_one_error_line(result, r"error: .*keep\.json: cannot write file: Permission denied")
    assert list(outdir.iterdir()) == []


def test_output_into_a_folder_that_cannot_be_written_is_exit_2(tmp_path):
    # a regular file where the output's folder should be: no user, root included, can
    # create a file in it (a read-only folder would stop everyone but root, and CI is root)
    blocker = tmp_path / "ro"
    blocker.write_text("a file, not a folder")
    result = run("compile", CORRIDOR, "-o", blocker / "c.slugsin")
    assert_one_error_line(result, r"error: .*c\.slugsin: cannot write file: .+")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ro"]
    assert blocker.read_text() == "a file, not a folder"


# --- the slugs backend without a binary -----------------------------------------------------


def test_slugs_backend_without_a_binary_says_how_to_provide_one(spec_file, monkeypatch):
    monkeypatch.setenv("PATH", "")
    monkeypatch.delenv("TEAMSYNTH_SLUGS", raising=False)
    result = run("synthesize", spec_file(KEEP_X), "--backend", "slugs")
    assert_one_error_line(result, r"error: .+")
    for hint in ("--slugs", "TEAMSYNTH_SLUGS", "PATH"):
        assert hint in result.stderr


# --- colour ---------------------------------------------------------------------------------

FORCED = {"FORCE_COLOR": "1", "TERM": "xterm-256color", "NO_COLOR": None}


@pytest.mark.parametrize("no_color", [None, ""], ids=["unset", "empty"])
def test_forced_colour_does_colour_the_verdict(spec_file, no_color):
    # the control for the two tests below: without NO_COLOR (or with it empty, which
    # no-color.org says to ignore) there are escapes to remove
    result = run("synthesize", spec_file(NO_MOVE), env={**FORCED, "NO_COLOR": no_color})
    assert result.exit_code == 1
    assert ANSI.search(result.stdout)


def test_no_color_environment_variable_removes_every_escape(spec_file):
    result = run("synthesize", spec_file(NO_MOVE), env={**FORCED, "NO_COLOR": "1"})
    assert result.exit_code == 1
    assert "unrealizable" in result.stdout
    assert not ANSI.search(result.stdout + result.stderr)


def test_no_color_flag_removes_every_escape(spec_file):
    result = run("synthesize", spec_file(NO_MOVE), "--no-color", env=FORCED)
    assert result.exit_code == 1
    assert "unrealizable" in result.stdout
    assert not ANSI.search(result.stdout + result.stderr)


# --- the installed console script -----------------------------------------------------------


def test_the_installed_script_reports_a_syntax_error_in_one_line_without_traceback(spec_file):
    script = Path(sys.executable).parent / ("teamsynth.exe" if os.name == "nt" else "teamsynth")
    assert script.exists(), f"no console script beside {sys.executable}"
    path = spec_file(SYNTAX_ERROR)
    proc = subprocess.run(
        [str(script), "synthesize", str(path), "--json"],
        capture_output=True,
        text=True,
        timeout=60,
        env={**os.environ, "NO_COLOR": "1"},
    )
    assert proc.returncode == 2, proc.stderr
    assert proc.stdout == ""
    assert proc.stderr == f"error: {path}:9:4: premature end of formula: expected a formula\n"


def test_synthesize_with_the_attractor_layers_writes_a_strategy_verify_accepts(tmp_path):
    out = tmp_path / "attractor.json"
    result = run("synthesize", CORRIDOR, "--layers", "attractor", "-o", out)
    assert result.exit_code == 0, result.output
    checked = run("verify", CORRIDOR, out, "--json")
    assert json.loads(checked.stdout) == {"ok": True, "semantics": "standard", "problems": []}
