"""Structured slugs → slugsin, as SLUGS's own compiler (tools/StructuredSlugsParser) does it.

What follows SLUGS: sections may come in any order and repeat (their lines are joined in
file order); comment and blank lines inside sections are kept; the output lists [INPUT] and
[OUTPUT], then the non-empty declaration sections [OBSERVABLE_INPUT], [UNOBSERVABLE_INPUT],
[CONTROLLABLE_INPUT], then the non-empty formula sections in the order ENV_TRANS, ENV_INIT,
SYS_TRANS, SYS_INIT, ENV_LIVENESS, SYS_LIVENESS. Integers become bits (see `integers`); the
"Variable limits" constraints of an input (of any *_INPUT section) are appended to ENV_INIT
(unprimed) and ENV_TRANS (primed), those of an output to SYS_INIT and SYS_TRANS. A line is
copied unchanged when it already is slugsin by SLUGS's test: it contains the token `$`, or,
read right to left, its tokens (`& | ^` binary, `!` unary, `0 1` and declared booleans or
bits, primed or not) leave exactly one formula on the stack. Every other line is infix (see
`infix`).

Beyond SLUGS: trailing `# comments` are allowed (and dropped); a line is a section header
only if it reads `[NAME]`, so a formula may start with `[` (SLUGS takes any line starting with
`[` for a header); negative minimums work (SLUGS's compiler loops forever on them); `^` and
`-` work (see `infix`); variables are checked against the section that mentions them, as
SLUGS itself does when it reads the result; and every error names file:line:col.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from teamsynth import budget
from teamsynth.errors import Location, SpecSyntaxError
from teamsynth.io import read_text
from teamsynth.slugs import infix, integers
from teamsynth.slugs.integers import Variable
from teamsynth.slugs.nogc import cyclic_gc_paused
from teamsynth.slugs.slugsin import EXTRA_SECTIONS, parse_slugsin

DECLARATIONS = ("INPUT", "OUTPUT", *EXTRA_SECTIONS)
#: formula sections, in the order SLUGS's compiler writes them
FORMULAS = ("ENV_TRANS", "ENV_INIT", "SYS_TRANS", "SYS_INIT", "ENV_LIVENESS", "SYS_LIVENESS")
SECTIONS = ("INPUT", "OUTPUT", "ENV_INIT", "SYS_INIT", "ENV_TRANS", "SYS_TRANS",
            "ENV_LIVENESS", "SYS_LIVENESS", *EXTRA_SECTIONS)  # fmt: skip
_NAME = re.compile(r"[A-Za-z_.][A-Za-z0-9_.]*\Z")
#: a section header; SLUGS takes every line starting with '[' for one, we allow `[a & b] | c`
_HEADER = re.compile(r"\[[A-Za-z_]+\]\Z")
_RANGE = re.compile(r"\s*(-?\d+)\s*\.\.\.\s*(-?\d+)\s*\Z")


@dataclass(frozen=True)
class _Line:
    """A line of the user's file: `text` has its trailing comment removed, `kind` says what
    it is: 'blank', 'comment' (whole-line, kept as written) or 'content'."""

    text: str
    number: int
    kind: str
    commented: bool = False  # content followed by a trailing comment

    @property
    def col(self) -> int:
        return len(self.text) - len(self.text.lstrip()) + 1


def _classify(raw: str, number: int) -> _Line:
    stripped = raw.strip()
    if not stripped:
        return _Line("", number, "blank")
    if stripped.startswith("#"):
        return _Line(stripped, number, "comment")
    text = raw.split("#", 1)[0].rstrip()
    return _Line(text, number, "content", commented="#" in raw)


def _sections(text: str, source: str) -> dict[str, list[_Line]]:
    lines: dict[str, list[_Line]] = {s: [] for s in SECTIONS}
    current: str | None = None
    checks = budget.current()
    for number, raw in enumerate(text.splitlines(), start=1):
        checks.check()
        line = _classify(raw, number)
        content = line.text.strip()
        if line.kind == "content" and _HEADER.match(content):
            name = content[1:-1]
            if name not in lines:
                hint = f"; did you mean [{name.upper()}]?" if name.upper() in lines else ""
                valid = ", ".join(f"[{s}]" for s in SECTIONS)
                raise SpecSyntaxError(
                    f"unknown section '{content}'{hint}; sections are: {valid}",
                    Location(source, number, line.col),
                )
            current = name
        elif current is not None:
            lines[current].append(line)
        elif line.kind == "content":
            raise SpecSyntaxError(
                "text before the first section header (e.g. [INPUT])",
                Location(source, number, line.col),
            )
    return lines


def _declare(line: _Line, kind: str, source: str, known: dict[str, Variable]) -> Variable:
    def error(message: str, col: int) -> SpecSyntaxError:
        return SpecSyntaxError(message, Location(source, line.number, col))

    name, colon, rest = line.text.partition(":")
    shown = name.strip()
    col = line.col
    if not _NAME.match(shown) or shown in infix.KEYWORDS:
        why = " (a keyword)" if shown in infix.KEYWORDS else ""
        raise error(
            f"'{shown}' is not a variable name{why}: expected letters, digits, '_' or '.', "
            "not starting with a digit (e.g. 'door' or 'x:0...7')",
            col,
        )
    if shown in known:
        raise error(f"variable '{shown}' declared twice", col)
    if not colon:
        return Variable(shown, kind, (shown,))
    found = _RANGE.match(rest)
    rest_col = line.text.index(":") + 2
    if found is None:
        raise error(f"expected a range MIN...MAX after '{shown}:' (e.g. {shown}:0...7)", rest_col)
    low, high = int(found[1]), int(found[2])
    if low > high:
        raise error(
            f"empty range {low}...{high}: the minimum must not exceed the maximum", rest_col
        )
    return integers.integer_variable(shown, kind, low, high)


#: which variables each formula section may mention, as in slugsin (kind, primed) → ok
_ALLOWED = {
    "ENV_INIT": (lambda v, p: v.kind == "input" and not p, "only unprimed inputs"),
    "SYS_INIT": (lambda v, p: not p, "only unprimed inputs and outputs"),
    "ENV_TRANS": (lambda v, p: not (p and v.kind == "output"), "no primed outputs"),
}


def _prefix_problem(tokens: list[str], booleans: set[str]) -> tuple[int, str] | None:
    """None if the tokens already are slugsin by SLUGS's test (see the module docstring);
    otherwise the index of the token where the test failed and why."""
    if "$" in tokens:
        return None
    depth = 0
    for i in range(len(tokens) - 1, -1, -1):
        tok = tokens[i]
        if tok in ("&", "|", "^"):
            if depth < 2:
                return i, f"operator '{tok}' lacks its two operands"
            depth -= 1
        elif tok in ("0", "1") or (tok[:-1] if tok.endswith("'") else tok) in booleans:
            depth += 1
        elif tok != "!":
            return i, f"'{tok}' is not a declared boolean, a bit (like x@1) or 0/1"
    if depth == 1:
        return None
    return 0, f"the tokens make {depth} formulas instead of one"


def _token_cols(text: str) -> list[int]:
    cols, pos = [], 0
    for tok in text.split():
        pos = text.index(tok, pos)
        cols.append(pos + 1)
        pos += len(tok)
    return cols


@dataclass
class _Compiled:
    declared: dict[str, list[str]]  # declaration section → output lines (bits, comments)
    formulas: dict[str, list[str]]  # formula section → output lines
    passthrough: list[tuple[str, _Line]]  # lines copied as slugsin, checked afterwards
    #: formula section → the user's line number of each formula line (None: a range limit)
    numbers: dict[str, list[int | None]] = field(default_factory=dict)


def _declare_all(
    lines: dict[str, list[_Line]], source: str
) -> tuple[dict[str, Variable], dict[str, list[str]]]:
    variables: dict[str, Variable] = {}
    declared: dict[str, list[str]] = {s: [] for s in DECLARATIONS}
    for section in DECLARATIONS:
        kind = "output" if section == "OUTPUT" else "input"
        for line in lines[section]:
            if line.kind != "content":
                declared[section].append(line.text)
                continue
            var = _declare(line, kind, source, variables)
            variables[var.name] = var
            declared[section].extend(var.bits)
    return variables, declared


def _translate(
    line: _Line, section: str, variables: dict[str, Variable], source: str, booleans: set[str]
) -> str | None:
    """The slugsin of a content line, or None when it already is slugsin."""
    tokens = line.text.split()
    problem = _prefix_problem(tokens, booleans)
    if problem is None:
        return None
    if tokens[0] in ("&", "|", "^"):  # no infix formula starts so: a slugsin line with a typo
        i, why = problem
        col = _token_cols(line.text)[i]
        where = Location(source, line.number, col)
        raise SpecSyntaxError(f"not a slugsin (prefix) formula: {why}", where)
    allowed, why_not = _ALLOWED.get(section, (lambda v, p: True, ""))
    ctx = infix.Context(variables, section, source, line.number, allowed, why_not)
    return infix.translate(line.text, ctx)


def _compile(text: str, source: str) -> _Compiled:
    lines = _sections(text, source)
    variables, declared = _declare_all(lines, source)
    booleans = {b for v in variables.values() for b in v.bits}
    formulas: dict[str, list[str]] = {s: [] for s in FORMULAS}
    numbers: dict[str, list[int | None]] = {s: [] for s in FORMULAS}
    passthrough: list[tuple[str, _Line]] = []
    checks = budget.current()
    checks.counting(sum(len(lines[s]) for s in FORMULAS), "line")
    for section in FORMULAS:
        for line in lines[section]:
            checks.advance()
            if line.kind != "content":
                formulas[section].append(line.text)
                continue
            done = _translate(line, section, variables, source, booleans)
            if done is None:
                passthrough.append((section, line))
            formulas[section].append(line.text.strip() if done is None else done)
            numbers[section].append(line.number)
    for var in variables.values():
        for primed, where in ((False, "INIT"), (True, "TRANS")):
            limit = integers.limit_formula(var, primed) if var.is_integer else None
            if limit is not None:
                owner = "ENV" if var.kind == "input" else "SYS"
                formulas[f"{owner}_{where}"] += [integers.limit_comment(var, primed), limit]
                numbers[f"{owner}_{where}"].append(None)
    return _Compiled(declared, formulas, passthrough, numbers)


def _check_passthrough(compiled: _Compiled, source: str) -> None:
    """Parse the copied slugsin lines as slugsin, reporting errors at the user's line."""
    if not compiled.passthrough:
        return
    inputs = [v for s in DECLARATIONS if s != "OUTPUT" for v in compiled.declared[s]]
    out = ["[INPUT]", *inputs, "[OUTPUT]", *compiled.declared["OUTPUT"]]
    where: dict[int, int] = {}
    for section, line in compiled.passthrough:
        out.append(f"[{section}]")
        out.append(line.text)
        where[len(out)] = line.number
    try:
        parse_slugsin("\n".join(out), source)
    except SpecSyntaxError as e:
        loc = e.location
        at = where.get(loc.line) if loc is not None and loc.line is not None else None
        col = loc.col if loc is not None else None
        raise SpecSyntaxError(e.message, Location(source, at, col)) from None


def compile_structured(text: str, source: str = "<spec>") -> str:
    """The slugsin text of a structured-slugs text; SpecSyntaxError (file:line:col) if bad."""
    return compile_structured_numbered(text, source)[0]


def compile_structured_numbered(
    text: str, source: str = "<spec>"
) -> tuple[str, dict[str, tuple[int | None, ...]]]:
    """`compile_structured`'s slugsin, and per formula section the structured-slugs line
    number of each of its formulas in order (None for a range limit the compiler added):
    the n-th formula of a section in the slugsin came from that line."""
    with budget.current().running("compiling the structured slugs"), cyclic_gc_paused():
        compiled = _compile(text, source)
        _check_passthrough(compiled, source)
    out: list[str] = []
    for section in DECLARATIONS:
        body = compiled.declared[section]
        if body or section in ("INPUT", "OUTPUT"):
            out += [f"[{section}]", *body, ""]
    for section in FORMULAS:
        if compiled.formulas[section]:
            out += [f"[{section}]", *compiled.formulas[section], ""]
    numbers = {s: tuple(n) for s, n in compiled.numbers.items()}
    return "\n".join(out) + "\n", numbers


def read_structured(path: str | Path) -> str:
    """Compile a structured-slugs file; errors name the file."""
    with budget.current().running("reading the spec"):
        text = read_text(path, SpecSyntaxError)
    return compile_structured(text, str(path))


def is_structured(text: str) -> bool:
    """Whether `text` needs compiling: it declares an integer, or has a line that is not
    slugsin (infix, or with a trailing comment). Unreadable text counts as structured, so
    that the compiler reports what is wrong with it."""
    try:
        lines = _sections(text, "<spec>")
    except SpecSyntaxError:
        return True
    booleans: set[str] = set()
    for section in DECLARATIONS:
        for line in lines[section]:
            if line.kind == "content":
                if ":" in line.text:
                    return True
                booleans.add(line.text.strip())
    for section in FORMULAS:
        for line in lines[section]:
            if line.kind == "content" and (
                line.commented or _prefix_problem(line.text.split(), booleans) is not None
            ):
                return True
    return False
