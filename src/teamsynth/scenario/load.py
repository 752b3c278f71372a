"""Scenario YAML → `Scenario`, every error a `ScenarioError` at the user's line and column.

Schema (every key below is the whole set of keys allowed at its level; unknown keys are errors)::

    name: door                  # optional; defaults to the file's stem
    grid:                       # required
      map: |                    # required; '#' wall, '.' free; row 0 is north; all rows one length
        #############
        #.......#...#
        #...#.......#
        #############
      cell_size: 1.0            # optional, metres (> 0), for waypoints; default 1.0
    obstacle_types:             # optional; NAME -> how an obstacle of that type is resolved
      door:      {action: push,  resolve_at: self}        # S_r = {r}
      uncertain: {action: sense, resolve_at: neighbours}  # S_r = free N/E/S/W neighbours of r
      gate:      {action: open,  resolve_at: [14, [2, 3]]} # S_r = these cells
    hidden:                     # optional; the actual world, unknown at synthesis time
      - {cell: 47, type: door}
      - {cell: 34, type: uncertain, traversable: false}
      - {cell: 60, type: uncertain, traversable: random, seed: 7}
    agents:                     # required, at least one; scenario order is kept
      quad:
        capabilities: [fly, sense]   # required; names (an obstacle type's action is one)
        motion: omni                 # required; omni | heading
        start: 14                    # required
        patrol: [54, 49]             # exactly one objective: patrol | visit | stay
      digit: {capabilities: [push, grab], motion: heading, start: 71, heading: E,
              patrol: [58, 28], others: ignore}
      walker:
        ...
        others:                      # per agent (one not listed is ignored), or one setting
          quad:                      # for all: ignore (default) | observe | avoid
            belief:
              radius: 4              # > 0, Euclidean, in cells
              regions:               # optional; a partition of the free cells
                west: [14, [2, 3], {from: [1, 1], to: [5, 7]}]   # cells and rectangles
                east: [{from: [1, 9], to: [5, 11]}]
          digit: observe             # ignore | observe | avoid
    collisions: {walker-digit: false}  # optional; over the capability rule (Scenario.collide)

- A cell is an index (row * cols + col) or `[row, col]`; it must be inside the grid and free.
- Names (agents, obstacle types, capabilities, actions) are letters, digits and `_`, starting
  with a letter or `_`; they become parts of spec variable names.
- `heading` (N, E, S or W) is required for `motion: heading` and not allowed for `omni`.
- Objectives: `patrol: [A, B]` (two different cells, A then B, forever); `visit: [cells...]`
  (in order, at least one); `stay: true` (stay at the start) or `stay: CELL` (go there and
  stay); the model keeps the cells, so `stay: true` is `Stay(start)`.
- `others`: `ignore` (default; the paper's quadcopter flies above Digit), `observe` or
  `avoid` (its older spelling) for every other agent, or a mapping per other agent; a belief's
  regions must cover every free cell once (a rectangle's corners are included, its walls left
  out); an agent cannot model itself. `collisions` keys are two different agents `A-B`, each
  pair once, their values true or false.
- `traversable` (an uncertain region's truth once sensed): true, false or random; omitted, the
  obstacle has no such truth (a door is passable once opened). `random` is drawn at load time
  from `seed` (an integer, default the cell index), the same on every run and machine; `seed`
  is only allowed with `random`.

Errors: YAML syntax, unreadable or non-UTF-8 files, unknown or duplicate keys (duplicate agent
names too), missing keys, wrong types, ragged map rows, unknown map characters, cells outside the
grid or in a wall, two hidden obstacles on one cell, an unknown obstacle type, an agent starting
on a hidden obstacle, and an objective target that no path of the agent's motion model reaches
(`validate.first_unreachable`: each target from where the previous one was reached, starting
from the state the spec starts in, so a heading agent standing; a patrol is checked A, B, A).
Warnings (`validate.check_scenario`) are for things a run survives.
"""

from __future__ import annotations

import difflib
import math
import random
import re
from collections.abc import Sequence
from pathlib import Path

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from teamsynth.errors import Location, ScenarioError
from teamsynth.io import read_text
from teamsynth.scenario.model import (
    OTHERS_SETTINGS,
    Agent,
    BeliefRegion,
    CollisionRule,
    Grid,
    Heading,
    HiddenObstacle,
    Motion,
    Objective,
    ObstacleType,
    Patrol,
    ResolveAt,
    Scenario,
    Sight,
    Stay,
    TeammateModel,
    Visit,
)
from teamsynth.scenario.motion import Pose, cell_of
from teamsynth.scenario.validate import (
    State,
    first_unreachable,
    reachable_cells,
    start_state,
)

TOP_KEYS = ("name", "grid", "obstacle_types", "hidden", "agents", "collisions")
GRID_KEYS = ("map", "cell_size")
TYPE_KEYS = ("action", "resolve_at")
HIDDEN_KEYS = ("cell", "type", "traversable", "seed")
OBJECTIVES = ("patrol", "visit", "stay")
AGENT_KEYS = ("capabilities", "motion", "start", "heading", *OBJECTIVES, "others")
OTHERS = tuple(OTHERS_SETTINGS)
#: the settings one other agent may be given in the per-agent form of `others`
SIGHTS = ("ignore", "observe", "avoid", "belief")
BELIEF_KEYS = ("radius", "regions")
RECTANGLE_KEYS = ("from", "to")

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_CELL = "a cell (an index or [row, col])"


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate the scenario file at `path`."""
    return parse_scenario(read_text(path, ScenarioError), str(path))


def parse_scenario(text: str, source: str = "<scenario>") -> Scenario:
    """Validate scenario YAML `text`; `source` names it in error locations."""
    return _Reader(text, source).scenario()


class _Reader:
    def __init__(self, text: str, source: str):
        self.text = text
        self.source = source
        self.lines = text.splitlines()

    # -- YAML nodes ------------------------------------------------------------------------

    def compose(self) -> Node | None:
        try:
            self.loader = yaml.SafeLoader(self.text)
            return self.loader.get_single_node()
        except yaml.MarkedYAMLError as e:
            mark = e.problem_mark or e.context_mark
            problem = e.problem or e.context or "cannot be read"
            if e.problem and e.context:
                at_line = f", line {e.context_mark.line + 1}" if e.context_mark else ""
                problem = f"{e.problem} ({e.context}{at_line})"
            raise ScenarioError(_line(f"invalid YAML: {problem}"), self.at_mark(mark)) from e
        except yaml.reader.ReaderError as e:
            pos = e.position
            col = pos - self.text.rfind("\n", 0, pos)
            where = Location(self.source, self.text.count("\n", 0, pos) + 1, col)
            raise ScenarioError(
                f"invalid YAML: character #x{e.character:04x} is not allowed ({e.reason})"
                if isinstance(e.character, int)
                else f"invalid YAML: {e.reason}",
                where,
            ) from e
        except yaml.YAMLError as e:
            raise ScenarioError(_line(f"invalid YAML: {e}"), Location(self.source)) from e
        except RecursionError as e:
            raise ScenarioError("invalid YAML: nested too deeply", Location(self.source)) from e

    def at_mark(self, mark: yaml.Mark | None) -> Location:
        if mark is None:
            return Location(self.source)
        return Location(self.source, mark.line + 1, mark.column + 1)

    def at(self, node: Node) -> Location:
        return self.at_mark(node.start_mark)

    def fail(self, node: Node, message: str) -> ScenarioError:
        return ScenarioError(_line(message), self.at(node))

    def mapping(
        self,
        node: Node,
        what: str,
        keys: Sequence[str] | None,
        required: Sequence[str] = (),
        item: str = "key",
        at: Node | None = None,
    ) -> dict[str, tuple[ScalarNode, Node]]:
        """A mapping's entries by key, in order; `keys` None allows any name."""
        if not isinstance(node, MappingNode):
            raise self.fail(node, f"{what} must be a mapping, not {_describe(node)}")
        out: dict[str, tuple[ScalarNode, Node]] = {}
        for key_node, value in node.value:
            if not isinstance(key_node, ScalarNode):
                raise self.fail(
                    key_node, f"{what}: a key must be a name, not {_describe(key_node)}"
                )
            key = key_node.value
            if key in out:
                first = out[key][0].start_mark.line + 1
                raise self.fail(
                    key_node, f"duplicate {item} '{key}' in {what} (first at line {first})"
                )
            if keys is not None and key not in keys:
                close = difflib.get_close_matches(key, keys, n=1)
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                raise self.fail(
                    key_node, f"unknown key '{key}' in {what}{hint}; keys are: {', '.join(keys)}"
                )
            if keys is None and not _NAME.match(key):
                raise self.fail(key_node, f"{what}: '{key}' is not a name (letters, digits, _)")
            out[key] = (key_node, value)
        for key in required:
            if key not in out:
                raise self.fail(at or node, f"{what} has no '{key}'")
        return out

    def value(self, node: Node, what: str, expected: str) -> object:
        """A scalar's Python value, as YAML's safe loader would build it."""
        if not isinstance(node, ScalarNode):
            raise self.fail(node, f"{what} must be {expected}, not {_describe(node)}")
        try:
            return self.loader.construct_object(node)
        except yaml.MarkedYAMLError as e:
            raise self.fail(node, f"{what}: {e.problem}") from e
        except (yaml.YAMLError, ValueError, TypeError, OverflowError) as e:
            raise self.fail(node, f"{what}: cannot read {_describe(node)}") from e

    def integer(self, node: Node, what: str, expected: str = "an integer") -> int:
        v = self.value(node, what, expected)
        if not isinstance(v, int) or isinstance(v, bool):
            raise self.fail(node, f"{what} must be {expected}, not {_describe(node)}")
        return v

    def positive(self, node: Node, what: str, expected: str) -> float:
        """A finite number above zero."""
        v = self.value(node, what, expected)
        if (
            isinstance(v, bool)
            or not isinstance(v, int | float)
            or not (math.isfinite(v) and v > 0)
        ):
            raise self.fail(node, f"{what} must be {expected}, not {_describe(node)}")
        return float(v)

    def name(self, node: Node, what: str) -> str:
        if not isinstance(node, ScalarNode) or not _NAME.match(node.value):
            raise self.fail(
                node, f"{what} must be a name (letters, digits, _), not {_describe(node)}"
            )
        return node.value

    def choice(self, node: Node, what: str, owner: str, choices: Sequence[str], plural: str) -> str:
        if isinstance(node, ScalarNode) and node.value in choices:
            return node.value
        raise self.fail(
            node,
            f"unknown {what} {_describe(node)} for {owner}; {plural} are: {', '.join(choices)}",
        )

    def sequence(self, node: Node, what: str, expected: str) -> list[Node]:
        if not isinstance(node, SequenceNode):
            raise self.fail(node, f"{what} must be {expected}, not {_describe(node)}")
        return list(node.value)

    def cell(self, node: Node, what: str, grid: Grid) -> int:
        size = f"{grid.rows}x{grid.cols} grid"
        if isinstance(node, SequenceNode):
            if len(node.value) != 2:
                raise self.fail(node, f"{what} must be {_CELL}, not a list of {len(node.value)}")
            row = self.integer(node.value[0], f"{what}'s row")
            col = self.integer(node.value[1], f"{what}'s column")
            if not grid.inside(row, col):
                raise self.fail(
                    node,
                    f"{what} [{row}, {col}] is outside the {size} "
                    f"(rows 0..{grid.rows - 1}, columns 0..{grid.cols - 1})",
                )
            cell = grid.cell(row, col)
        else:
            cell = self.integer(node, what, _CELL)
            if not 0 <= cell < grid.rows * grid.cols:
                raise self.fail(
                    node,
                    f"{what} {cell} is outside the {size} (cells 0..{grid.rows * grid.cols - 1})",
                )
        if cell in grid.walls:
            row, col = grid.row_col(cell)
            raise self.fail(node, f"{what} {cell} [{row}, {col}] is a wall")
        return cell

    # -- the schema --------------------------------------------------------------------------

    def scenario(self) -> Scenario:
        root = self.compose()
        if root is None:
            raise ScenarioError(
                f"empty scenario; expected a mapping with keys: {', '.join(TOP_KEYS)}",
                Location(self.source, 1, 1),
            )
        top = self.mapping(root, "scenario", TOP_KEYS, required=("grid", "agents"))
        name = Path(self.source).stem or "scenario"
        if "name" in top:
            node = top["name"][1]
            if not isinstance(node, ScalarNode) or not node.value.strip() or "\n" in node.value:
                raise self.fail(node, f"name must be one line of text, not {_describe(node)}")
            name = node.value
        grid = self.grid(top["grid"][1])
        types: tuple[ObstacleType, ...] = ()
        if "obstacle_types" in top:
            types = self.obstacle_types(top["obstacle_types"][1], grid)
        hidden = self.hidden(top["hidden"][1], grid, types) if "hidden" in top else ()
        agents = self.agents(top["agents"][1], grid, hidden)
        collisions = self.collisions(top["collisions"][1], agents) if "collisions" in top else ()
        return Scenario(name, grid, types, hidden, agents, self.source, collisions)

    def grid(self, node: Node) -> Grid:
        entries = self.mapping(node, "grid", GRID_KEYS, required=("map",))
        rows, cols, walls = self.grid_map(entries["map"][1])
        cell_size = 1.0
        if "cell_size" in entries:
            cell_size = self.positive(
                entries["cell_size"][1], "grid cell_size", "a positive number"
            )
        return Grid(rows, cols, walls, cell_size)

    def grid_map(self, node: Node) -> tuple[int, int, frozenset[int]]:
        if not isinstance(node, ScalarNode) or node.tag != "tag:yaml.org,2002:str":
            raise self.fail(node, f"grid map must be text (map: |), not {_describe(node)}")
        lines = node.value.split("\n")
        first = next((i for i, s in enumerate(lines) if s.strip()), len(lines))
        last = max((i for i, s in enumerate(lines) if s.strip()), default=-1)
        if first > last:
            raise self.fail(node, "grid map is empty; draw it with '#' (wall) and '.' (free)")

        def where(i: int, col: int) -> Location:
            # In a literal block (|) line i of the text is file line mark+1+i, after the indent.
            line = node.start_mark.line + 1 + i
            if node.style == "|" and line < len(self.lines) and self.lines[line].endswith(lines[i]):
                indent = len(self.lines[line]) - len(lines[i])
                return Location(self.source, line + 1, indent + col + 1)
            return self.at(node)

        rows = lines[first : last + 1]
        cols = len(rows[0])
        walls = set()
        for r, row in enumerate(rows):
            if len(row) != cols:
                raise ScenarioError(
                    f"grid map row {r} has {len(row)} columns, row 0 has {cols}; "
                    "every row must be the same length",
                    where(first + r, min(len(row), cols)),
                )
            for c, char in enumerate(row):
                if char == "#":
                    walls.add(r * cols + c)
                elif char != ".":
                    raise ScenarioError(
                        f"unknown map character {char!r} at row {r}, column {c}; "
                        "use '#' for a wall and '.' for a free cell",
                        where(first + r, c),
                    )
        free = len(rows) * cols - len(walls)
        if free < 2:
            # one free cell: nowhere to move, and an agent's cell a variable of zero bits,
            # which no automaton carries for the runtime to read its state from
            raise self.fail(node, f"grid map has {free} free cells; a team needs at least 2")
        return len(rows), cols, frozenset(walls)

    def obstacle_types(self, node: Node, grid: Grid) -> tuple[ObstacleType, ...]:
        out = []
        entries = self.mapping(node, "obstacle_types", None, item="obstacle type")
        for type_name, (key_node, value) in entries.items():
            what = f"obstacle type '{type_name}'"
            fields = self.mapping(value, what, TYPE_KEYS, TYPE_KEYS, at=key_node)
            action = self.name(fields["action"][1], f"{what} action")
            at_node = fields["resolve_at"][1]
            cells: tuple[int, ...] = ()
            if isinstance(at_node, SequenceNode):
                if not at_node.value:
                    raise self.fail(at_node, f"{what} resolve_at lists no cells")
                cells = tuple(self.cell(c, f"{what} resolve_at cell", grid) for c in at_node.value)
                resolve_at = ResolveAt.CELLS
            elif isinstance(at_node, ScalarNode) and at_node.value in ("self", "neighbours"):
                resolve_at = ResolveAt(at_node.value)
            else:
                raise self.fail(
                    at_node,
                    f"unknown resolve_at {_describe(at_node)} for {what}; "
                    "use self, neighbours or a list of cells",
                )
            out.append(ObstacleType(type_name, action, resolve_at, cells, self.at(key_node)))
        return tuple(out)

    def hidden(
        self, node: Node, grid: Grid, types: tuple[ObstacleType, ...]
    ) -> tuple[HiddenObstacle, ...]:
        type_names = [t.name for t in types]
        out: list[HiddenObstacle] = []
        for i, item in enumerate(self.sequence(node, "hidden", "a list of obstacles")):
            what = f"hidden obstacle {i + 1}"
            fields = self.mapping(item, what, HIDDEN_KEYS, required=("cell", "type"))
            cell = self.cell(fields["cell"][1], f"{what} cell", grid)
            for j, other in enumerate(out):
                if other.cell == cell:
                    raise self.fail(
                        fields["cell"][1],
                        f"{what}: cell {cell} already holds hidden obstacle {j + 1} ({other.type})",
                    )
            type_node = fields["type"][1]
            if not isinstance(type_node, ScalarNode) or type_node.value not in type_names:
                listed = ", ".join(type_names) if type_names else "(none; add obstacle_types)"
                raise self.fail(
                    type_node, f"unknown obstacle type {_describe(type_node)}; types are: {listed}"
                )
            out.append(
                HiddenObstacle(
                    cell, type_node.value, self.traversable(fields, what, cell), self.at(item)
                )
            )
        return tuple(out)

    def traversable(self, fields: dict, what: str, cell: int) -> bool | None:
        if "traversable" not in fields:
            if "seed" in fields:
                raise self.fail(fields["seed"][0], f"{what}: seed needs traversable: random")
            return None
        node = fields["traversable"][1]
        if isinstance(node, ScalarNode) and node.value == "random":
            seed = cell
            if "seed" in fields:
                seed = self.integer(fields["seed"][1], f"{what} seed")
            return random.Random(seed).random() < 0.5
        if "seed" in fields:
            raise self.fail(fields["seed"][0], f"{what}: seed needs traversable: random")
        v = self.value(node, f"{what} traversable", "true, false or random")
        if not isinstance(v, bool):
            raise self.fail(
                node, f"{what} traversable must be true, false or random, not {_describe(node)}"
            )
        return v

    def agents(
        self, node: Node, grid: Grid, hidden: tuple[HiddenObstacle, ...]
    ) -> tuple[Agent, ...]:
        entries = self.mapping(node, "agents", None, item="agent")
        if not entries:
            raise self.fail(node, "agents: a scenario needs at least one agent")
        names = tuple(entries)
        return tuple(
            self.agent(name, key, value, grid, hidden, names)
            for name, (key, value) in entries.items()
        )

    def agent(
        self,
        name: str,
        key: Node,
        node: Node,
        grid: Grid,
        hidden: tuple[HiddenObstacle, ...],
        names: tuple[str, ...],
    ) -> Agent:
        what = f"agent '{name}'"
        fields = self.mapping(node, what, AGENT_KEYS, ("capabilities", "motion", "start"), at=key)
        capabilities: list[str] = []
        for c in self.sequence(
            fields["capabilities"][1], f"{what} capabilities", "a list of names"
        ):
            capability = self.name(c, f"{what} capability")
            if capability in capabilities:
                raise self.fail(c, f"{what}: capability '{capability}' is listed twice")
            capabilities.append(capability)
        motions = [m.value for m in Motion]
        motion = Motion(self.choice(fields["motion"][1], "motion", what, motions, "motions"))
        start_node = fields["start"][1]
        start = self.cell(start_node, f"{what} start", grid)
        for h in hidden:
            if h.cell == start:
                raise self.fail(start_node, f"{what} starts on the hidden {h.type} at cell {start}")
        heading = None
        if motion is Motion.HEADING:
            if "heading" not in fields:
                raise self.fail(key, f"{what} has heading motion but no 'heading' (N, E, S or W)")
            headings = [h.value for h in Heading]
            heading = Heading(
                self.choice(fields["heading"][1], "heading", what, headings, "headings")
            )
        elif "heading" in fields:
            raise self.fail(fields["heading"][0], f"{what} has omni motion, which has no heading")
        objective = self.objective(what, key, fields, grid, start)
        target_node = fields[objective.kind][1]
        begin = start_state(motion, start, heading)
        self.check_reachable(what, target_node, objective, grid, motion, begin)
        others = "ignore"
        teammates: tuple[tuple[str, TeammateModel], ...] = ()
        if "others" in fields:
            others_node = fields["others"][1]
            if isinstance(others_node, MappingNode):
                teammates = self.teammates(others_node, what, name, names, grid)
            else:
                others = self.choice(others_node, "others setting", what, OTHERS, "settings")
        return Agent(
            name,
            frozenset(capabilities),
            motion,
            start,
            heading,
            objective,
            others,
            self.at(key),
            teammates,
        )

    def teammates(
        self, node: MappingNode, what: str, me: str, names: tuple[str, ...], grid: Grid
    ) -> tuple[tuple[str, TeammateModel], ...]:
        """`others` per agent: NAME -> ignore | observe | avoid | {belief: {...}}."""
        valid = ", ".join(n for n in names if n != me) or "(none)"
        out = []
        for other, (key, value) in self.mapping(node, f"{what} others", None, item="agent").items():
            if other == me:
                raise self.fail(key, f"{what} cannot model itself; other agents are: {valid}")
            if other not in names:
                raise self.fail(
                    key, f"{what} others: unknown agent '{other}'; other agents are: {valid}"
                )
            whose = f"{what}'s model of '{other}'"
            if isinstance(value, MappingNode):
                model = self.belief(value, whose, grid)
            else:
                sight = self.choice(value, "model", whose, SIGHTS, "models")
                if sight == "belief":
                    raise self.fail(value, f"{whose}: belief needs {{belief: {{radius: R}}}}")
                model = TeammateModel(OTHERS_SETTINGS[sight], location=self.at(value))
            out.append((other, model))
        return tuple(out)

    def belief(self, node: MappingNode, whose: str, grid: Grid) -> TeammateModel:
        """`{belief: {radius: R, regions: {NAME: [cells or rectangles], ...}}}`."""
        (key, body) = self.mapping(node, whose, ("belief",), ("belief",))["belief"]
        fields = self.mapping(body, f"{whose} belief", BELIEF_KEYS, ("radius",), at=key)
        radius_node = fields["radius"][1]
        r = self.positive(radius_node, f"{whose} belief radius", "a positive number of cells")
        regions: tuple[BeliefRegion, ...] = ()
        if "regions" in fields:
            regions = self.regions(fields["regions"][1], f"{whose} belief regions", grid)
        return TeammateModel(Sight.BELIEF, float(r), regions, self.at(key))

    def regions(self, node: Node, what: str, grid: Grid) -> tuple[BeliefRegion, ...]:
        """Named regions that partition the free cells: each free cell in exactly one."""
        owner: dict[int, str] = {}
        out = []
        for name, (key, value) in self.mapping(node, what, None, item="region").items():
            cells: list[int] = []
            for item in self.sequence(value, f"{what} '{name}'", "a list of cells or rectangles"):
                for cell in self.region_item(item, f"{what} '{name}'", grid):
                    if cell in owner:
                        row, col = grid.row_col(cell)
                        raise self.fail(
                            item,
                            f"{what}: cell {cell} [{row}, {col}] is in both '{owner[cell]}' "
                            f"and '{name}'; regions must not overlap",
                        )
                    owner[cell] = name
                    cells.append(cell)
            if not cells:
                raise self.fail(key, f"{what}: region '{name}' has no free cell")
            out.append(BeliefRegion(name, tuple(sorted(cells))))
        missing = [c for c in grid.free_cells if c not in owner]
        if not out:
            raise self.fail(node, f"{what}: give at least one region, or leave regions out")
        if missing:
            row, col = grid.row_col(missing[0])
            more = f" and {len(missing) - 1} more" if len(missing) > 1 else ""
            raise self.fail(
                node,
                f"{what} must cover every free cell; cell {missing[0]} [{row}, {col}]{more} "
                "is in none",
            )
        return tuple(out)

    def region_item(self, node: Node, what: str, grid: Grid) -> list[int]:
        """A cell, or a rectangle `{from: [r0, c0], to: [r1, c1]}` (corners included; its
        walls left out)."""
        if not isinstance(node, MappingNode):
            return [self.cell(node, f"{what} cell", grid)]
        corners = self.mapping(node, f"{what} rectangle", RECTANGLE_KEYS, RECTANGLE_KEYS)
        (r0, c0), (r1, c1) = (
            grid.row_col(self.cell_or_wall(corners[k][1], f"{what} rectangle {k}", grid))
            for k in RECTANGLE_KEYS
        )
        return [
            grid.cell(r, c)
            for r in range(min(r0, r1), max(r0, r1) + 1)
            for c in range(min(c0, c1), max(c0, c1) + 1)
            if grid.free(grid.cell(r, c))
        ]

    def cell_or_wall(self, node: Node, what: str, grid: Grid) -> int:
        """A cell inside the grid that may be a wall (a rectangle's corner)."""
        walls = Grid(grid.rows, grid.cols, frozenset(), grid.cell_size)
        return self.cell(node, what, walls)

    def collisions(self, node: Node, agents: tuple[Agent, ...]) -> tuple[CollisionRule, ...]:
        """`collisions: {A-B: true|false, ...}`: whether agents A and B can collide, over the
        capability rule (a flier does not collide with a non-flier)."""
        names = [a.name for a in agents]
        valid = ", ".join(names)
        if not isinstance(node, MappingNode):
            raise self.fail(node, f"collisions must be a mapping, not {_describe(node)}")
        out: list[CollisionRule] = []
        for key, value in node.value:
            text = key.value if isinstance(key, ScalarNode) else ""
            pair = text.split("-")
            if len(pair) != 2 or not all(_NAME.match(p) for p in pair):
                raise self.fail(
                    key, f"collisions: a key is two agent names joined by '-', not {_describe(key)}"
                )
            for p in pair:
                if p not in names:
                    raise self.fail(key, f"collisions: unknown agent '{p}'; agents are: {valid}")
            if pair[0] == pair[1]:
                raise self.fail(key, f"collisions: '{text}' pairs an agent with itself")
            members = frozenset(pair)
            for rule in out:
                if rule.agents == members:
                    raise self.fail(key, f"collisions: the pair '{text}' is given twice")
            collide = self.value(value, f"collisions '{text}'", "true or false")
            if not isinstance(collide, bool):
                raise self.fail(
                    value, f"collisions '{text}' must be true or false, not {_describe(value)}"
                )
            out.append(CollisionRule(members, collide, self.at(key)))
        return tuple(out)

    def objective(self, what: str, key: Node, fields: dict, grid: Grid, start: int) -> Objective:
        given = [k for k in OBJECTIVES if k in fields]
        if not given:
            raise self.fail(key, f"{what} has no objective; give one of: {', '.join(OBJECTIVES)}")
        if len(given) > 1:
            raise self.fail(
                fields[given[1]][0],
                f"{what} has two objectives ({given[0]} and {given[1]}); give exactly one",
            )
        kind = given[0]
        key_node, node = fields[kind]
        here = self.at(key_node)
        if kind == "stay":
            if isinstance(node, ScalarNode) and node.tag == "tag:yaml.org,2002:bool":
                if self.value(node, f"{what} stay", "true") is True:
                    return Stay(start, location=here)
                raise self.fail(node, f"{what} stay must be true (stay at the start) or {_CELL}")
            return Stay(self.cell(node, f"{what} stay", grid), location=here)
        items = self.sequence(node, f"{what} {kind}", "a list of cells")
        cells = tuple(self.cell(c, f"{what} {kind} target", grid) for c in items)
        if kind == "patrol" and (len(cells) != 2 or cells[0] == cells[1]):
            raise self.fail(node, f"{what} patrol needs two different cells [A, B]")
        if kind == "visit" and not cells:
            raise self.fail(node, f"{what} visit lists no cells")
        if kind == "patrol":
            return Patrol(*cells, location=here)
        return Visit(cells, location=here)

    def check_reachable(
        self, what: str, node: Node, objective: Objective, grid: Grid, motion: Motion, start: State
    ) -> None:
        targets = list(objective.cells)
        if isinstance(objective, Patrol):
            targets.append(targets[0])  # A, B and back to A
        i = first_unreachable(grid, motion, start, targets)
        if i is None:
            return
        where = node.value[i % len(node.value)] if isinstance(node, SequenceNode) else node
        here = cell_of(start)
        origin = f"its start {here}" if i == 0 else f"{objective.kind} target {targets[i - 1]}"
        hint = ""
        if isinstance(start, Pose) and grid.neighbour(here, start.heading) is None:
            hint = (
                f" (it starts standing, facing {start.heading.value} into a wall or the edge, "
                "and restarts only straight ahead)"
            )
        elif (
            motion is Motion.HEADING
            and i == 0
            and targets[0] in reachable_cells(grid, Motion.OMNI, [here])
        ):
            hint = " (heading motion never reverses)"
        raise self.fail(
            where, f"{what} cannot reach {objective.kind} target {targets[i]} from {origin}{hint}"
        )


def _describe(node: Node) -> str:
    if isinstance(node, MappingNode):
        return "a mapping"
    if isinstance(node, SequenceNode):
        return "a list"
    kind = node.tag.rsplit(":", 1)[-1]
    if kind == "null":
        return "nothing"
    text = node.value if len(node.value) <= 30 else node.value[:27] + "..."
    return repr(text) if kind == "str" else f"{kind} {text}"


def _line(message: str) -> str:
    """Messages are one line: escape any line break a user's text brings in."""
    return message.replace("\r", "\\r").replace("\n", "\\n")
