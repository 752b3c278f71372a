"""Campaign YAML → `Campaign`, every error at the user's line and column (as a scenario's).

Schema (every key below is the whole set allowed at its level; unknown keys are errors)::

    name: rooms-small           # optional; defaults to the file's stem
    scenarios:                  # required: a generated family, files, or both
      generate:                 # each parameter one value or a list of them (a variation)
        size: [7, 9, 7x13]      # required; N (an N x N grid) or ROWSxCOLS
        rooms: 2x2              # DOWNxACROSS (default 2x2)
        fliers: [1, 2]          # omni agents that sense (default 2)
        walkers: 1              # heading agents that push (default 2)
        doors: 2                # doors, uncertain cells, how many of them blocked, gaps per
        uncertain: 2            # wall, interior walls, open, objective: as `teamsynth
        blocked: 1              # generate`'s options (defaults: drawn per gap)
      files: [../scenarios/door.yaml]   # relative to this file
    seeds: 3                    # generated scenarios: seeds 0..2, or a list [0, 5, 9]
    repetitions: 1              # each combination run this many times (default 1)
    run:                        # each setting one value or a list of them (a variation)
      coordination: [resynthesis, assignable]
      assign: [nearest, first]
      sensing_range: [0, 2]
      others: [ignore, observe] # the teammate model of every agent (default: the scenario's)
      cycles: 1                 # also deadlock_ticks, max_ticks (teamsynth simulate's)
    limits:                     # per run: CPU seconds, wall seconds, resident MiB
      cpu_s: 120
      wall_s: 300
      memory_mib: 2048

Every combination of the generated family's values, the seeds, the files and the run
settings is one run, `repetitions` times.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from yaml.nodes import Node, ScalarNode, SequenceNode

from teamsynth.errors import Location, ScenarioError
from teamsynth.io import read_text
from teamsynth.scenario.generate import OBJECTIVES, Family

# the scenario reader's node helpers, so that a campaign's errors read as a scenario's do
from teamsynth.scenario.load import _describe, _Reader

TOP_KEYS = ("name", "scenarios", "seeds", "repetitions", "run", "limits")
SCENARIO_KEYS = ("generate", "files")
GENERATE_KEYS = (
    "size", "rooms", "open", "gaps", "doors", "uncertain", "blocked", "interior_walls",
    "fliers", "walkers", "objective",
)  # fmt: skip
RUN_KEYS = ("coordination", "assign", "sensing_range", "others", "cycles", "deadlock_ticks",
            "max_ticks")  # fmt: skip
LIMIT_KEYS = ("cpu_s", "wall_s", "memory_mib")
CHOICES = {
    "coordination": ("resynthesis", "assignable"),
    "assign": ("nearest", "first"),
    "others": ("ignore", "observe"),
    "objective": OBJECTIVES,
}
#: the smallest value of each integer setting
MINIMUM = {"gaps": 1, "fliers": 0, "walkers": 0, "doors": 0, "uncertain": 0, "blocked": 0,
           "interior_walls": 0, "sensing_range": 0, "cycles": 1, "deadlock_ticks": 1,
           "max_ticks": 1}  # fmt: skip
#: what a run does when the campaign does not say (teamsynth simulate's defaults)
RUN_DEFAULTS: dict[str, Any] = {
    "coordination": "resynthesis",
    "assign": "nearest",
    "sensing_range": 0,
    "others": None,  # the scenario's own teammate models
    "cycles": 2,
    "deadlock_ticks": 20,
    "max_ticks": 10_000,
}
_BY = re.compile(r"(\d+)x(\d+)\Z")
_FILE_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*\Z")


@dataclass(frozen=True)
class Limits:
    """What one run may take: CPU seconds, wall seconds, resident MiB."""

    cpu_s: float = 300.0
    wall_s: float = 600.0
    memory_mib: int = 2048


@dataclass(frozen=True)
class Campaign:
    name: str
    source: str
    #: every generated scenario: each combination of the family's values, with each seed
    families: tuple[Family, ...]
    files: tuple[Path, ...]
    #: every combination of the run settings, each a full set (RUN_DEFAULTS filled in)
    settings: tuple[dict[str, Any], ...]
    repetitions: int
    limits: Limits


def load_campaign(path: str | Path) -> Campaign:
    """Read and validate the campaign file at `path`."""
    return parse_campaign(read_text(path, ScenarioError), str(path))


def parse_campaign(text: str, source: str = "<campaign>") -> Campaign:
    return _CampaignReader(text, source).campaign()


class _CampaignReader(_Reader):
    def campaign(self) -> Campaign:
        root = self.compose()
        if root is None:
            raise ScenarioError(
                f"empty campaign; expected a mapping with keys: {', '.join(TOP_KEYS)}",
                Location(self.source, 1, 1),
            )
        top = self.mapping(root, "campaign", TOP_KEYS, required=("scenarios",))
        name = Path(self.source).stem or "campaign"
        if "name" in top:
            name = self.campaign_name(top["name"][1])
        seeds = self.seeds(top["seeds"][1]) if "seeds" in top else (0,)
        families, files = self.scenarios(top["scenarios"][1], seeds)
        settings: list[dict[str, Any]] = [dict(RUN_DEFAULTS)]
        if "run" in top:
            settings = self.settings(top["run"][1])
        repetitions = 1
        if "repetitions" in top:
            repetitions = self.at_least(top["repetitions"][1], "repetitions", 1)
        limits = self.limits(top["limits"][1]) if "limits" in top else Limits()
        return Campaign(name, self.source, families, files, tuple(settings), repetitions, limits)

    def campaign_name(self, node: Node) -> str:
        """A name that can be a file's (the default database is NAME.duckdb)."""
        if not isinstance(node, ScalarNode) or not _FILE_NAME.match(node.value):
            raise self.fail(
                node,
                "campaign name must be letters, digits, '_', '-' and '.' (it names the "
                f"database file), not {_describe(node)}",
            )
        return node.value

    # -- values and lists of them ----------------------------------------------------------

    def at_least(self, node: Node, what: str, minimum: int) -> int:
        value = self.integer(node, what)
        if value < minimum:
            raise self.fail(node, f"{what} must be at least {minimum}, not {value}")
        return value

    def values(self, node: Node, what: str, read: Callable[[Node, str], Any]) -> list[Any]:
        """One value, or a list of them (a variation): each read by `read`, none twice."""
        nodes = node.value if isinstance(node, SequenceNode) else [node]
        if not nodes:
            raise self.fail(node, f"{what} lists no values; give one or more")
        out: list[Any] = []
        for item in nodes:
            value = read(item, what)
            if value in out:
                raise self.fail(item, f"{what} lists {_describe(item)} twice")
            out.append(value)
        return out

    def setting(self, node: Node, key: str) -> Any:
        """One value of the setting `key` (generate's or run's)."""
        if key in CHOICES:
            return self.choice(node, key, "the campaign", CHOICES[key], f"{key} settings")
        if key == "open":
            value = self.value(node, key, "true or false")
            if not isinstance(value, bool):
                raise self.fail(node, f"open must be true or false, not {_describe(node)}")
            return value
        if key in ("size", "rooms"):
            return self.by(node, key)
        return self.at_least(node, key, MINIMUM[key])

    def by(self, node: Node, what: str) -> tuple[int, int]:
        """N (size only: N x N) or AxB."""
        if isinstance(node, ScalarNode):
            match = _BY.match(node.value.strip())
            if match:
                return int(match[1]), int(match[2])
            if what == "size" and node.value.strip().isdigit():
                return int(node.value), int(node.value)
        shape = "N or ROWSxCOLS, e.g. 9 or 7x13" if what == "size" else "DOWNxACROSS, e.g. 2x2"
        raise self.fail(node, f"{what} must be {shape}, not {_describe(node)}")

    # -- the sections ------------------------------------------------------------------------

    def seeds(self, node: Node) -> tuple[int, ...]:
        if isinstance(node, SequenceNode):
            return tuple(self.values(node, "seeds", lambda n, w: self.integer(n, w)))
        return tuple(range(self.at_least(node, "seeds (a count)", 1)))

    def scenarios(
        self, node: Node, seeds: tuple[int, ...]
    ) -> tuple[tuple[Family, ...], tuple[Path, ...]]:
        entries = self.mapping(node, "scenarios", SCENARIO_KEYS)
        if not entries:
            raise self.fail(node, "scenarios names none; give generate, files or both")
        families: tuple[Family, ...] = ()
        if "generate" in entries:
            families = self.family(entries["generate"][1], seeds)
        files: tuple[Path, ...] = ()
        if "files" in entries:
            files = tuple(self.values(entries["files"][1], "files", self.file))
        return families, files

    def family(self, node: Node, seeds: tuple[int, ...]) -> tuple[Family, ...]:
        entries = self.mapping(node, "scenarios generate", GENERATE_KEYS, required=("size",))
        axes = {k: self.values(v, k, self.setting) for k, (_, v) in entries.items()}
        out = []
        for combination in itertools.product(*axes.values()):
            chosen = dict(zip(axes, combination, strict=True))
            rows, cols = chosen.pop("size")
            for seed in seeds:
                family = Family(rows, cols, seed=seed, **chosen)
                self.meetable(family, node)
                out.append(family)
        return tuple(out)

    def meetable(self, family: Family, node: Node) -> None:
        """A family the generator refuses is refused here, before any run, at its section."""
        from teamsynth.scenario.generate import layout

        try:
            layout(family)
        except ValueError as e:
            raise self.fail(node, f"scenarios generate: {family.default_name()}: {e}") from e

    def file(self, node: Node, what: str) -> Path:
        if not isinstance(node, ScalarNode) or not node.value.strip():
            raise self.fail(node, f"{what} must list file names, not {_describe(node)}")
        path = Path(self.source).parent / node.value
        if not path.is_file():
            raise self.fail(node, f"scenario file {node.value} not found (at {path})")
        return path.resolve()

    def settings(self, node: Node) -> list[dict[str, Any]]:
        entries = self.mapping(node, "run", RUN_KEYS)
        axes = {k: self.values(v, k, self.setting) for k, (_, v) in entries.items()}
        return [
            {**RUN_DEFAULTS, **dict(zip(axes, combination, strict=True))}
            for combination in itertools.product(*axes.values())
        ]

    def limits(self, node: Node) -> Limits:
        entries = self.mapping(node, "limits", LIMIT_KEYS)
        got: dict[str, Any] = {}
        for key, (_, value) in entries.items():
            if key == "memory_mib":
                got[key] = self.at_least(value, key, 64)
            else:
                got[key] = self.positive(value, key, "a positive number of seconds")
        return Limits(**got)
