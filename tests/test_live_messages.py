"""The live message schema (version 1): JSON lines and LCM carry the same messages, a message
that breaks the schema is refused saying why, and the checked-in LCM Python is what lcm-gen
makes of lcmtypes/*.lcm."""

from __future__ import annotations

import filecmp
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from teamsynth.live import messages as m

ROOT = Path(__file__).resolve().parents[1]

names = st.text(st.characters(codec="utf-8", exclude_characters="\x00"), min_size=1, max_size=12)
numbers = st.floats(allow_nan=False, allow_infinity=False, width=64)
cells = st.integers(0, 2**31 - 1)

positions = st.builds(
    m.Observation, st.just("position"), names, numbers, st.none(), numbers, numbers
)
sensings = st.builds(
    m.Observation,
    st.just("sensed"),
    names,
    numbers,
    cells,
    obstacle=names,
    status=st.sampled_from(m.STATUSES),
)
dones = st.builds(
    m.Observation,
    st.just("done"),
    names,
    numbers,
    cells,
    action=names,
    outcome=st.sampled_from(m.OUTCOMES),
)
observations = st.one_of(
    positions, sensings, dones, st.builds(m.Observation, st.just("arrived"), names, numbers, cells)
)
commands = st.one_of(
    st.builds(
        m.Command,
        st.just("goto"),
        names,
        numbers,
        st.integers(1, 2**62),
        cells,
        numbers,
        numbers,
        st.sampled_from(["", "N", "E", "S", "W"]),
    ),
    st.builds(
        m.Command, st.just("act"), names, numbers, st.integers(1, 2**62), cells, action=names
    ),
    st.builds(m.Command, st.just("hold"), names, numbers, st.integers(1, 2**62)),
    st.builds(
        m.Command, st.just("end"), st.just("*"), numbers, st.integers(1, 2**62), outcome=names
    ),
)


@given(observations)
def test_an_observation_round_trips_through_json_lines_and_lcm(o):
    assert m.observation_from_json(m.encode_json(o)) == o
    assert m.observation_from_lcm(m.observation_to_lcm(o)) == o


@given(commands)
def test_a_command_round_trips_through_json_lines_and_lcm(c):
    assert m.command_from_json(m.encode_json(c)) == c
    assert m.command_from_lcm(m.command_to_lcm(c)) == c


@pytest.mark.parametrize(
    ("line", "why"),
    [
        (b"{not json", "not JSON"),
        (b"[1, 2]", "a message is a JSON object"),
        (b'{"kind": "arrived"}', "unknown schema version None"),
        (b'{"v": 1, "kind": "fly", "agent": "quad", "stamp": 1}', "unknown observation 'fly'"),
        (b'{"v": 1, "kind": "arrived", "stamp": 1, "cell": 3}', "names its agent"),
        (b'{"v": 1, "kind": "arrived", "agent": "quad", "cell": 3}', "finite 'stamp'"),
        (b'{"v": 1, "kind": "arrived", "agent": "quad", "stamp": 1}', "has a 'cell'"),
        (b'{"v": 1, "kind": "position", "agent": "quad", "stamp": 1, "x": 1}', "both 'x' and 'y'"),
        (b'{"v": 1, "kind": "arrived", "agent": "q", "stamp": 1, "cell": "3"}', "'cell' must be"),
        (b'{"v": 1, "kind": "arrived", "agent": "q", "stamp": 1, "cell": true}', "'cell' must be"),
        (
            b'{"v": 1, "kind": "sensed", "agent": "q", "stamp": 1, "cell": 3, "obstacle": "door"}',
            "a 'status', one of: closed, unknown, traversable, not traversable",
        ),
        (
            b'{"v": 1, "kind": "done", "agent": "q", "stamp": 1, "cell": 3, "action": "push"}',
            "an 'outcome', one of: opened",
        ),
    ],
)
def test_a_message_outside_the_schema_is_refused_saying_why(line, why):
    with pytest.raises(m.MessageError, match=why):
        m.observation_from_json(line)


def test_lcm_bytes_that_are_no_observation_are_refused():
    with pytest.raises(m.MessageError, match="not an observation_t"):
        m.observation_from_lcm(b"\x00" * 12)
    command = m.command_to_lcm(m.Command("hold", "quad", 0.0, 1))
    with pytest.raises(m.MessageError, match="not an observation_t"):
        m.observation_from_lcm(command)  # another type's fingerprint


def test_the_lcm_python_is_lcm_gens_output_of_the_lcm_types(tmp_path):
    lcm_gen = shutil.which("lcm-gen", path=str(Path(sys.executable).parent))
    if lcm_gen is None:
        pytest.fail("lcm-gen is not beside the interpreter: pip install -e '.[live]'")
    types = sorted(str(p) for p in (ROOT / "lcmtypes").glob("*.lcm"))
    subprocess.run([lcm_gen, "-p", "--ppath", str(tmp_path), *types], check=True, timeout=30)
    checked_in = ROOT / "src/teamsynth/live/teamsynth_lcm"
    files = sorted(p.name for p in (tmp_path / "teamsynth_lcm").iterdir())
    assert files == sorted(p.name for p in checked_in.glob("*.py"))
    _, differ, missing = filecmp.cmpfiles(tmp_path / "teamsynth_lcm", checked_in, files, False)
    assert (differ, missing) == ([], []), (
        "run: lcm-gen -p --ppath src/teamsynth/live lcmtypes/*.lcm"
    )
