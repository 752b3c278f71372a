"""The slugsin format: sections of prefix-notation formulas, one per line.

Which variables a section may mention follows SLUGS: ENV_INIT inputs only; SYS_INIT inputs
and outputs; ENV_TRANS those plus primed inputs; SYS_TRANS and both liveness sections
everything, primed outputs included.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from teamsynth.budget import current
from teamsynth.errors import Location, SpecSyntaxError
from teamsynth.io import read_text
from teamsynth.slugs.formula import BINARY, FALSE, TRUE, UNARY, Formula
from teamsynth.slugs.nogc import cyclic_gc_paused

#: the eight GR(1) sections, in the order SLUGS writes them
SECTIONS = (
    "INPUT",
    "OUTPUT",
    "ENV_INIT",
    "SYS_INIT",
    "ENV_TRANS",
    "SYS_TRANS",
    "ENV_LIVENESS",
    "SYS_LIVENESS",
)
#: sections of SLUGS's imperfect-information and controllable-input modes: kept, not solved
EXTRA_SECTIONS = ("OBSERVABLE_INPUT", "UNOBSERVABLE_INPUT", "CONTROLLABLE_INPUT")
FORMULA_SECTIONS = SECTIONS[2:]


@dataclass(frozen=True)
class Clause:
    """One formula line of a section, with its source text and line number."""

    formula: Formula
    text: str
    line: int


@dataclass(frozen=True)
class Spec:
    """A GR(1) specification in slugsin form. Variables keep declaration order."""

    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    env_init: tuple[Clause, ...] = ()
    sys_init: tuple[Clause, ...] = ()
    env_trans: tuple[Clause, ...] = ()
    sys_trans: tuple[Clause, ...] = ()
    env_liveness: tuple[Clause, ...] = ()
    sys_liveness: tuple[Clause, ...] = ()
    #: OBSERVABLE_INPUT etc.: (section name, raw lines) for backends that understand them
    extra: tuple[tuple[str, tuple[str, ...]], ...] = ()
    source: str = "<spec>"
    text: str = field(default="", repr=False, compare=False)

    def section(self, name: str) -> tuple[Clause, ...]:
        return getattr(self, name.lower())

    @property
    def variables(self) -> tuple[str, ...]:
        return self.inputs + self.outputs


def _allowed(section: str, inputs: tuple[str, ...], outputs: tuple[str, ...]) -> set[str]:
    pre_in, pre_out = set(inputs), set(outputs)
    post_in = {v + "'" for v in inputs}
    post_out = {v + "'" for v in outputs}
    return {
        "ENV_INIT": pre_in,
        "SYS_INIT": pre_in | pre_out,
        "ENV_TRANS": pre_in | pre_out | post_in,
    }.get(section, pre_in | pre_out | post_in | post_out)


def _describe(section: str) -> str:
    return {
        "ENV_INIT": "only unprimed inputs",
        "SYS_INIT": "only unprimed inputs and outputs",
        "ENV_TRANS": "no primed outputs",
    }.get(section, "any declared variable")


class _FormulaParser:
    """Reads one prefix formula from whitespace-separated tokens. Columns are found only for
    an error message: working them out for every token took a third of parsing a large spec
    (Belief_Evasion, 613 K tokens)."""

    def __init__(self, text: str, line: int, source: str, allowed: set[str], section: str):
        self.text = text
        self.tokens = text.split()
        self.pos = 0
        self.line = line
        self.source = source
        self.allowed = allowed
        self.section = section
        self.declared: set[str] = set()

    def column(self, index: int) -> int:
        """The 1-based column of token `index` (one past the text's end for a missing one)."""
        if index >= len(self.tokens):
            return len(self.text) + 1
        col = 0
        for tok in self.tokens[: index + 1]:
            col = self.text.index(tok, col) + len(tok)
        return col - len(self.tokens[index]) + 1

    def error(self, message: str, index: int) -> SpecSyntaxError:
        """An error at token `index`."""
        return SpecSyntaxError(message, Location(self.source, self.line, self.column(index)))

    def parse(self) -> Formula:
        f = self.formula()
        if self.pos < len(self.tokens):
            tok = self.tokens[self.pos]
            raise self.error(f"stray characters after the end of the formula: '{tok}'", self.pos)
        return f

    def next_token(self, what: str) -> str:
        if self.pos >= len(self.tokens):
            raise self.error(f"premature end of formula: expected {what}", self.pos)
        self.pos += 1
        return self.tokens[self.pos - 1]

    def number(self, what: str) -> int:
        tok = self.next_token(what)
        if not tok.isdigit():
            raise self.error(f"expected {what}, found '{tok}'", self.pos - 1)
        return int(tok)

    def formula(self) -> Formula:
        """One formula, by an explicit stack of unfinished operators and memory buffers, so
        that nesting is bounded by memory, not by Python's recursion limit. The loop reads
        tokens itself (not through `next_token`): it runs once per token of the spec."""
        unfinished: list[_Unfinished] = []
        buffers: list[_Unfinished] = []  # the buffers among them, innermost last
        checks = current()
        allowed = self.allowed
        tokens = self.tokens
        end = len(tokens)
        arity_of = _ARITY.get
        while True:
            pos = self.pos
            if pos % _TOKENS_PER_CHECK == 0:
                checks.check()
            if pos >= end:
                raise self.error("premature end of formula: expected a formula", pos)
            tok = tokens[pos]
            self.pos = pos + 1
            arity = arity_of(tok)
            if arity is not None:
                unfinished.append(_Unfinished(tok, arity, []))
                continue
            if tok in allowed:  # the common case first: a variable
                done = Formula("var", (), tok)
            elif tok == "$":
                n = self.number("the size of a memory buffer")
                if n == 0:
                    raise self.error("a memory buffer '$ 0' holds no formula", self.pos - 2)
                buffers.append(_Unfinished("$", n, []))
                unfinished.append(buffers[-1])
                continue
            else:
                done = self.leaf(tok, pos, buffers[-1].parts if buffers else None)
            # hand the finished formula up; each operator or buffer it completes finishes too
            while unfinished:
                top = unfinished[-1]
                parts = top.parts
                parts.append(done)
                if len(parts) < top.size:
                    break
                unfinished.pop()
                if top.op == "$":
                    buffers.pop()
                    done = parts[-1]  # a buffer stands for its last entry
                else:
                    done = Formula(top.op, tuple(parts))
            else:
                return done

    def leaf(self, tok: str, index: int, memory: list[Formula] | None) -> Formula:
        """A constant, a recall `? i` (of the innermost buffer's `memory`) or a variable the
        section does not allow (an error)."""
        if tok == "1":
            return TRUE
        if tok == "0":
            return FALSE
        if tok == "?":
            i = self.number("a memory index")
            if memory is None:
                raise self.error(f"bad recall '? {i}' outside any memory buffer '$ N'", index)
            if i >= len(memory):
                held = f"0..{len(memory) - 1}" if memory else "none yet"
                raise self.error(f"bad recall '? {i}': the buffer holds entries {held}", index)
            return memory[i]
        base = tok[:-1] if tok.endswith("'") else tok
        if base in self.declared:
            raise self.error(
                f"variable '{tok}' is not allowed in {self.section} ({_describe(self.section)})",
                index,
            )
        raise self.error(f"unknown variable '{tok}'", index)


#: operands of each operator
_ARITY = {**{op: 2 for op in BINARY}, **{op: 1 for op in UNARY}}


#: a line's formula checks the budget every so many tokens (a line may hold a whole spec)
_TOKENS_PER_CHECK = 4096


@dataclass(slots=True)
class _Unfinished:
    """An operator (`size` operands) or a memory buffer `$ size` still collecting `parts`."""

    op: str
    size: int
    parts: list[Formula] = field(default_factory=list)


def parse_slugsin(text: str, source: str = "<spec>") -> Spec:
    """Parse slugsin text. Raises SpecSyntaxError with file:line:col on any problem."""
    with current().running("parsing the slugsin"), cyclic_gc_paused():
        return _parse(text, source)


def _parse(text: str, source: str) -> Spec:
    checks = current()
    inputs: list[str] = []
    outputs: list[str] = []
    clauses: dict[str, list[Clause]] = {s: [] for s in FORMULA_SECTIONS}
    extra: dict[str, list[str]] = {}
    section: str | None = None
    pending: list[tuple[str, int, str]] = []  # formulas are parsed once all variables are known
    lines = text.splitlines()
    checks.counting(len(lines), "line")
    for lineno, raw in enumerate(lines, start=1):
        checks.advance()
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        col = raw.index(line[0]) + 1
        if line.startswith("["):
            name = line[1:-1] if line.endswith("]") else None
            if name not in SECTIONS and name not in EXTRA_SECTIONS:
                valid = ", ".join(f"[{s}]" for s in SECTIONS + EXTRA_SECTIONS)
                raise SpecSyntaxError(
                    f"unknown section '{line}'; sections are: {valid}",
                    Location(source, lineno, col),
                )
            section = name
            if name in EXTRA_SECTIONS:
                extra.setdefault(name, [])
            continue
        if section is None:
            raise SpecSyntaxError(
                "text before the first section header", Location(source, lineno, col)
            )
        if section in ("INPUT", "OUTPUT"):
            if len(line.split()) != 1 or line in ("1", "0") or line[0] in "&|^!$?" or "'" in line:
                raise SpecSyntaxError(
                    f"'{line}' is not a variable name", Location(source, lineno, col)
                )
            if line in inputs or line in outputs:
                raise SpecSyntaxError(
                    f"variable '{line}' declared twice", Location(source, lineno, col)
                )
            (inputs if section == "INPUT" else outputs).append(line)
        elif section in EXTRA_SECTIONS:
            extra[section].append(line)
        else:
            pending.append((section, lineno, raw))
    ins, outs = tuple(inputs), tuple(outputs)
    extra_vars = tuple(v for lines in extra.values() for v in lines)
    declared = set(ins) | set(outs) | set(extra_vars)
    checks.counting(len(pending), "formula")
    # variables of the extra sections are inputs of SLUGS's other modes: allowed where
    # inputs are, so such specs read (backends then decide whether they can solve them)
    allowed = {s: _allowed(s, ins + extra_vars, outs) for s in FORMULA_SECTIONS}
    for section, lineno, raw in pending:
        checks.advance()
        line = raw.strip()
        # a formula read before stands if the section allows every name in it: its line
        # number, and what else is declared, only show in errors, which are never kept
        formula = _PARSED.get(line)
        if formula is None or not allowed[section].issuperset(clause_names(line)):
            parser = _FormulaParser(raw, lineno, source, allowed[section], section)
            parser.declared = declared
            formula = parser.parse()
            if len(_PARSED) >= _KEPT:
                _PARSED.clear()
            _PARSED[line] = formula
        clauses[section].append(Clause(formula, line, lineno))
    return Spec(
        inputs=ins,
        outputs=outs,
        **{s.lower(): tuple(c) for s, c in clauses.items()},
        extra=tuple((k, tuple(v)) for k, v in extra.items()),
        source=source,
        text=text,
    )


#: formulas kept across parses: resynthesis parses specs that differ from the last in a few
#: lines (formulas are immutable, so specs may share them)
_PARSED: dict[str, Formula] = {}
_KEPT = 1 << 14


@lru_cache(maxsize=1 << 14)
def clause_names(text: str) -> frozenset[str]:
    """The variable names (primed ones with their prime) in a formula line."""
    return frozenset(t for t in text.split() if t not in _NOT_NAMES and not t.isdigit())


_NOT_NAMES = frozenset((*BINARY, *UNARY, "$", "?"))


def read_slugsin(path: str | Path) -> Spec:
    with current().running("reading the spec"):
        text = read_text(path, SpecSyntaxError)
    return parse_slugsin(text, str(path))


def write_slugsin(spec: Spec) -> str:
    """slugsin text of `spec`, sections in SLUGS's order (each formula line as it was read)."""
    out: list[str] = []
    for name in SECTIONS:
        if name == "INPUT":
            lines = list(spec.inputs)
        elif name == "OUTPUT":
            lines = list(spec.outputs)
        else:
            lines = [c.text for c in spec.section(name)]
        out.append(f"[{name}]")
        out.extend(lines)
        out.append("")
    for name, extra_lines in spec.extra:
        out.append(f"[{name}]")
        out.extend(extra_lines)
        out.append("")
    return "\n".join(out)
