"""One infix formula line of structured slugs, translated to a prefix slugsin formula.

The grammar is SLUGS's (tools/StructuredSlugsParser/grammar.wi, Parser.py), weakest first:
`<->`, `->` (both left-associative, like every binary operator here), `^`, `|`, `&`, the
temporal `U`/`W`, then the prefix operators `! ~ X next ()` (and temporal `F <> G []`), then
comparisons `= != < <= > >=` between sums, whose terms are integer variables, numbers and
parenthesised sums. A comparison is an atom, so `! x = 1` is `!(x = 1)`. As in SLUGS, 0 and 1
are numbers here (truth values are TRUE and FALSE), the temporal operators parse but are
refused (a GR(1) section line is a state or transition formula), and `*` is refused.

Beyond SLUGS: `^` is translated (SLUGS parses it, then fails), and `-` is subtraction. A
comparison is decided over the true integers, so `x - y < 0` holds exactly when x < y: sums
never wrap around or saturate, whatever the variables' ranges. And a disjunction of
comparisons of one integer with numbers, or of ranges of them, becomes one set of its values
(`_Translator._as_set`): the same meaning as comparison by comparison, in fewer formula nodes.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from functools import cache, lru_cache

from lark import Lark, Token, Tree
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken
from lark.lexer import Lexer

from teamsynth.errors import InvariantViolation, Location, SpecSyntaxError, check
from teamsynth.slugs import integers
from teamsynth.slugs.integers import Variable
from teamsynth.slugs.parser_tables import cached_lalr

GRAMMAR = r"""
?start: iff
?iff: imp | iff IFF imp -> iff
?imp: xor | imp IMP xor -> imp
?xor: disj | xor XOR disj -> xor
?disj: conj | disj OR conj -> disj
?conj: until | conj AND until -> conj
?until: unary | until (UNTIL | WEAK_UNTIL) unary -> temporal
?unary: cmp
    | NOT unary -> not_
    | (NEXT_X | NEXT_WORD) unary -> next_
    | _LPAR _RPAR unary -> next_
    | (FINALLY | GLOBALLY) unary -> temporal
    | (DIAMOND | BOX) unary -> temporal
?cmp: sum | sum (EQ | NE | LT | LE | GT | GE) sum -> cmp
?sum: product | sum PLUS product -> add | sum MINUS product -> sub
?product: atom | product STAR atom -> mul | atom LSBO atom -> lsbo
?atom: NAME -> name
    | NUMBER -> number
    | TRUE -> true
    | FALSE -> false
    | _LPAR iff _RPAR
    | _LSQB iff _RSQB

%declare IFF IMP XOR OR AND NOT EQ NE LT LE GT GE PLUS MINUS STAR _LPAR _RPAR _LSQB _RSQB
%declare NEXT_X NEXT_WORD TRUE FALSE FINALLY GLOBALLY UNTIL WEAK_UNTIL LSBO DIAMOND BOX
%declare NAME NUMBER
"""

#: how an expected terminal is named in an error message, in the order they are listed
_SHOWN = {
    "NAME": "a variable", "NUMBER": "a number", "TRUE": "TRUE", "FALSE": "FALSE",
    "NOT": "'!'", "NEXT_X": "'X'", "NEXT_WORD": "'next'", "_LPAR": "'('", "_RPAR": "')'",
    "_LSQB": "'['", "_RSQB": "']'", "AND": "'&'", "OR": "'|'", "XOR": "'^'", "IMP": "'->'",
    "IFF": "'<->'", "EQ": "'='", "NE": "'!='", "LT": "'<'", "LE": "'<='", "GT": "'>'",
    "GE": "'>='", "PLUS": "'+'", "MINUS": "'-'", "$END": "the end of the line",
}  # fmt: skip


#: parsed only to be refused with a clear message, so never suggested
_UNSUPPORTED = {"FINALLY", "GLOBALLY", "UNTIL", "WEAK_UNTIL", "DIAMOND", "BOX", "STAR", "LSBO"}

#: keywords (everything else of NAME's shape is a variable) and symbols, as in SLUGS's lexer
KEYWORDS = {"X": "NEXT_X", "next": "NEXT_WORD", "TRUE": "TRUE", "FALSE": "FALSE",
          "F": "FINALLY", "G": "GLOBALLY", "U": "UNTIL", "W": "WEAK_UNTIL",
          "LEASTSIGNIFICANTBITOVERWRITES": "LSBO"}  # fmt: skip
_SYMBOLS = {"<->": "IFF", "<-->": "IFF", "->": "IMP", "-->": "IMP", "^": "XOR", "|": "OR",
            "||": "OR", "\\/": "OR", "&": "AND", "&&": "AND", "/\\": "AND", "!": "NOT",
            "~": "NOT", "=": "EQ", "!=": "NE", "<": "LT", "<=": "LE", ">": "GT", ">=": "GE",
            "+": "PLUS", "-": "MINUS", "*": "STAR", "(": "_LPAR", ")": "_RPAR", "[": "_LSQB",
            "]": "_RSQB", "<>": "DIAMOND", "[]": "BOX"}  # fmt: skip
_LEXEME = re.compile(
    r"[ \t\f\r]*(?:(?P<NAME>[A-Za-z_.@][A-Za-z0-9_.@]*'?)|(?P<NUMBER>[0-9]+)|(?P<SYMBOL>"
    + "|".join(re.escape(s) for s in sorted(_SYMBOLS, key=len, reverse=True))
    + "))"
)


def _tokens(data: str) -> Iterator[Token]:
    """GRAMMAR's terminals by one regular expression, longest symbol first."""
    pos, end = 0, len(data.rstrip())
    while pos < end:
        m = _LEXEME.match(data, pos)
        if m is None or m.lastgroup is None:
            at = len(data) - len(data[pos:].lstrip())
            raise UnexpectedCharacters(data, at, 1, at + 1)
        kind, value = m.lastgroup, m[m.lastgroup]
        if kind == "NAME":
            kind = KEYWORDS.get(value, kind)
        elif kind == "SYMBOL":
            kind = _SYMBOLS[value]
        start = m.start(kind if kind in ("NAME", "NUMBER") else m.lastgroup)
        yield Token(kind, value, start, 1, start + 1)
        pos = m.end()


class _Lexer(Lexer):
    """`_tokens` as Lark's lexer: faster than Lark's general one, which shows on specs of
    thousands of lines."""

    def __init__(self, lexer_conf: object):
        pass

    def lex(self, data: str) -> Iterator[Token]:  # type: ignore[override]
        lexed = _LEXED.get(data)
        return iter(lexed) if lexed is not None else _tokens(data)


#: the line `_parse` has just lexed (for its shape) and hands to Lark, which would lex it again
_LEXED: dict[str, list[Token]] = {}


@cache
def _parser() -> Lark:
    return cached_lalr(GRAMMAR, "infix", lexer=_Lexer, maybe_placeholders=False)


@dataclass(frozen=True)
class Context:
    """What a formula line may refer to, and where it comes from (for error locations)."""

    variables: dict[str, Variable]
    section: str
    source: str
    line: int
    #: whether the section may mention a variable, unprimed (False) or primed (True)
    allowed: Callable[[Variable, bool], bool] = field(default=lambda v, primed: True)
    why_not: str = ""

    def error(self, message: str, col: int | None) -> SpecSyntaxError:
        return SpecSyntaxError(message, Location(self.source, self.line, col))


@dataclass
class _Linear:
    """Σ sign·(raw code of variable) + constant: the value of a sum, before encoding."""

    plus: list[integers.Bits] = field(default_factory=list)
    minus: list[integers.Bits] = field(default_factory=list)
    constant: int = 0

    def added(self, other: _Linear, sign: int) -> _Linear:
        plus, minus = (other.plus, other.minus) if sign > 0 else (other.minus, other.plus)
        return _Linear(self.plus + plus, self.minus + minus, self.constant + sign * other.constant)


def _col(node: Tree | Token) -> int | None:
    """Column of the first token of `node` (positions are not tracked: it is faster)."""
    while isinstance(node, Tree):
        if not node.children:
            return None
        node = node.children[0]
    return node.column


def _token(node: Tree, i: int) -> Token:
    """Child `i` of `node`, where the grammar puts a token (a name, a number, an operator)."""
    child = node.children[i]
    if isinstance(child, Token):
        return child
    raise InvariantViolation(f"internal invariant failed: child {i} of '{node.data}' is a token")


def _syntax_error(e: UnexpectedInput, text: str, ctx: Context) -> SpecSyntaxError:
    if isinstance(e, UnexpectedCharacters):
        return ctx.error(f"unexpected character {e.char!r}", e.column)
    offered = set(getattr(e, "accepts", None) or getattr(e, "expected", None) or ())
    offered -= _UNSUPPORTED
    expected = [shown for t, shown in _SHOWN.items() if t in offered]
    wanted = f"; expected {', '.join(expected)}" if expected else ""
    if isinstance(e, UnexpectedEOF) or (isinstance(e, UnexpectedToken) and e.token.type == "$END"):
        end = len(text.rstrip()) + 1
        for closer in ("_RPAR", "_RSQB"):
            if closer in offered:
                return ctx.error(f"a bracket is not closed; expected {_SHOWN[closer]}", end)
        return ctx.error(f"the formula ends too early{wanted}", end)
    assert isinstance(e, UnexpectedToken)
    return ctx.error(f"unexpected {e.token.value!r}{wanted}", e.column)


@lru_cache(maxsize=1 << 14)
def _parse(text: str) -> Tree:
    """The parse tree of one line. Cached because resynthesis at run time compiles specs
    that differ from the last one in a few lines (the motion model's hundreds stay); the
    translator only reads trees, and a line that fails to parse raises and is not cached.

    An LALR parser's moves depend on the terminals' kinds alone, never on their values, so
    lines of one *shape* (the same kinds in the same sequence: `cell = 14 -> cell' = 15` and
    `cell = 15 -> cell' = 16`) have one tree but for its tokens. A compiled spec's lines
    come in few shapes (a belief Digit's 566 formula lines in 132, 8,617 of 28,554 tokens),
    so each shape is parsed once and its tree rebuilt with each line's own tokens."""
    tokens = list(_tokens(text))
    shape = tuple(t.type for t in tokens)
    recipe = _RECIPES.get(shape)
    if recipe is not None:
        return _rebuilt(recipe, tokens)
    _LEXED[text] = tokens
    try:
        tree = _parser().parse(text)
    finally:
        _LEXED.pop(text, None)  # (another thread may have parsed the same line)
    if len(_RECIPES) >= _KEPT:
        _RECIPES.clear()
    _RECIPES[shape] = _recipe(tree, {t.start_pos: i for i, t in enumerate(tokens)})
    return tree


#: a tree as a program in post-order: an int pushes the line's token of that index, a pair
#: (data, n) replaces the last n values by a Tree of them
_Recipe = tuple["int | tuple[str | Token, int]", ...]
_RECIPES: dict[tuple[str, ...], _Recipe] = {}


def _recipe(tree: Tree, index_at: dict[int | None, int]) -> _Recipe:
    steps: list[int | tuple[str | Token, int]] = []
    todo: list[tuple[Tree | Token, bool]] = [(tree, False)]
    while todo:
        node, done = todo.pop()
        if isinstance(node, Token):
            steps.append(index_at[node.start_pos])
        elif done:
            steps.append((node.data, len(node.children)))
        else:
            todo.append((node, True))
            todo.extend((child, False) for child in reversed(node.children))
    return tuple(steps)


def _rebuilt(recipe: _Recipe, tokens: list[Token]) -> Tree:
    values: list = []
    for step in recipe:
        if isinstance(step, int):
            values.append(tokens[step])
        else:
            data, n = step
            children = values[len(values) - n :]
            del values[len(values) - n :]
            values.append(Tree(data, children))
    return values[0]


def translate(text: str, ctx: Context) -> str:
    """The prefix slugsin formula of one infix line (`text` is the line as written)."""
    # what a translation depends on: the line, the section's rules, and the declarations
    # of the names in it (a line's position only shows in its errors, which are not kept)
    key = (text, ctx.section, ctx.allowed, tuple(ctx.variables.get(n) for n in _names(text)))
    done = _TRANSLATED.get(key)
    if done is not None:
        return done
    try:
        tree = _parse(text)
    except UnexpectedInput as e:
        raise _syntax_error(e, text, ctx) from None
    done = _Translator(ctx).formula(tree, primed=False)
    if len(_TRANSLATED) >= _KEPT:
        _TRANSLATED.clear()
    _TRANSLATED[key] = done
    return done


#: translations kept, like the parse trees (`_parse`): resynthesis compiles specs that
#: differ from the last in a few lines, and translating a belief spec's teammate lines again
#: cost a third of a Digit's resynthesis
_TRANSLATED: dict[tuple, str] = {}
_KEPT = 1 << 14
_NAME = re.compile(r"[A-Za-z_.@][A-Za-z0-9_.@]*")


@lru_cache(maxsize=1 << 14)
def _names(text: str) -> tuple[str, ...]:
    """The distinct names in a line (variables and keywords alike), in order."""
    return tuple(dict.fromkeys(_NAME.findall(text)))


_BINARY = {"conj": "& {} {}", "disj": "| {} {}", "xor": "^ {} {}", "imp": "| ! {} {}",
           "iff": "! ^ {} {}"}  # fmt: skip


class _Translator:
    """Tree → prefix text by an explicit stack, so nesting is bounded by memory, not by
    Python's recursion limit (SLUGS's compiler recurses). Each step either gives its node's
    value at once or schedules its children and then a `_Combine` of their values; children
    run left to right, so the first error in the line is the one reported."""

    def __init__(self, ctx: Context):
        self.ctx = ctx

    def formula(self, root: Tree | Token, primed: bool) -> str:
        todo: list[tuple[Callable, Tree | Token, bool] | _Combine] = [(self._formula, root, primed)]
        values: list = []
        while todo:
            item = todo.pop()
            if isinstance(item, _Combine):
                args = values[len(values) - item.arity :]
                del values[len(values) - item.arity :]
                values.append(item.combine(*args))
                continue
            step, node, node_primed = item
            given = step(node, node_primed, todo)
            if given is not _LATER:
                values.append(given)
        check(len(values) == 1, "a formula line translates to one formula")
        return values[0]

    @staticmethod
    def _then(todo: list, combine: Callable, children: list[tuple[Callable, Tree | Token, bool]]):
        """Schedule `children` (in order), then `combine` of their values."""
        todo.append(_Combine(len(children), combine))
        todo.extend(reversed(children))
        return _LATER

    def variable(self, token: Token, primed: bool) -> tuple[Variable, bool]:
        name = str(token)
        if name.endswith("'"):
            if primed:
                raise self.ctx.error(
                    f"'{name}' is primed inside next(...); write it unprimed there", token.column
                )
            name, primed = name[:-1], True
        var = self.ctx.variables.get(name) or self._bit(name)
        if var is None:
            raise self.ctx.error(
                f"unknown variable '{name}'; variables are: {_listing(self.ctx.variables)}",
                token.column,
            )
        if not self.ctx.allowed(var, primed):
            shown = name + ("'" if primed else "")
            raise self.ctx.error(
                f"variable '{shown}' is not allowed in {self.ctx.section} ({self.ctx.why_not})",
                token.column,
            )
        return var, primed

    def _bit(self, name: str) -> Variable | None:
        """A bit of an integer named directly (`x@1`): a boolean, as in SLUGS."""
        base = name.split("@", 1)[0]
        owner = self.ctx.variables.get(base)
        if owner is not None and owner.is_integer and name in owner.bits:
            return Variable(name, owner.kind, (name,))
        return None

    def _formula(self, node: Tree | Token, primed: bool, todo: list):
        """The prefix text of a truth-valued node, or _LATER once its children are scheduled."""
        if isinstance(node, Token):  # a bare token cannot be a formula: grammar has aliases
            raise self.ctx.error(f"unexpected {node.value!r}", node.column)
        kind = node.data
        if kind == "disj":
            first, steps = _left_spine(node, ("disj",))
            as_set = self._as_set([first, *(right for _, right in steps)], primed)
            if as_set is not None:
                return as_set
        if kind in _BINARY:
            first, steps = _left_spine(node, _BINARY)

            def chain(text: str, *rights: str) -> str:
                for (step, _), right in zip(steps, rights, strict=True):
                    text = _BINARY[step].format(text, right)
                return text

            parts = [first, *(right for _, right in steps)]
            return self._then(todo, chain, [(self._formula, p, primed) for p in parts])
        if kind == "not_":
            child = node.children[-1]
            return self._then(todo, lambda text: "! " + text, [(self._formula, child, primed)])
        if kind == "next_":
            if primed:
                raise self.ctx.error("next(...) inside next(...) is not allowed", _col(node))
            todo.append((self._formula, node.children[-1], True))  # its value is the answer
            return _LATER
        if kind in ("true", "false"):
            return "1" if kind == "true" else "0"
        if kind == "name":
            var, is_primed = self.variable(_token(node, 0), primed)
            if var.is_integer:
                raise self.ctx.error(
                    f"'{var.name}' is an integer ({var.describe()}), not a truth value; "
                    f"compare it, e.g. '{var.name} = {var.low}'",
                    _col(node),
                )
            return var.bits[0] + ("'" if is_primed else "")
        if kind == "cmp":
            left, op, right = node.children

            def comparison(a: _Linear, b: _Linear) -> str:
                return integers.compare(
                    str(op), a.plus + b.minus, b.plus + a.minus, a.constant - b.constant
                )

            sides = [(self._number, left, primed), (self._number, right, primed)]
            return self._then(todo, comparison, sides)
        if kind == "temporal":
            op = next(t for t in node.children if isinstance(t, Token))
            raise self.ctx.error(
                f"temporal operator '{op}' is not allowed: a section line is a state or "
                "transition formula (the sections give the temporal structure)",
                op.column,
            )
        raise self.ctx.error(self._not_truth_value(node), _col(node))

    def _as_set(self, parts: list[Tree | Token], primed: bool) -> str | None:
        """The disjunction of `parts` as one set of values (`integers.member`), where each
        part compares one and the same integer variable (primed or not) with a number, or is
        a conjunction of such comparisons (a range); else None, and the parts are translated
        one by one (which reports any error in them)."""
        first: _Set | None = None  # every comparison must be of its variable
        pieces: list[integers.Codes] = []  # each part's codes
        for part in parts:
            if not isinstance(part, Tree):
                return None
            if part.data == "conj":
                head, steps = _left_spine(part, ("conj",))
                terms = [head, *(right for _, right in steps)]
            else:
                terms = [part]
            codes: integers.Codes | None = None
            for term in terms:
                if not isinstance(term, Tree) or term.data != "cmp":
                    return None
                one = self._compared(term, primed)
                if one is None or (first is not None and not first.same_variable(one)):
                    return None
                first = first or one
                codes = (
                    one.codes
                    if codes is None
                    else integers.intersection(codes, one.codes, one.size)
                )
            assert codes is not None  # (a spine has a first term)
            pieces.append(codes)
        if first is None:
            return None
        return _Set(first.var, first.primed, integers.union(*pieces)).formula()

    def _compared(self, node: Tree, primed: bool) -> _Set | None:
        """A comparison `x op n` (or `n op x`) of an integer variable the line may use, as
        the set of x's codes where it holds; else None."""
        left, op, right = node.children
        if isinstance(left, Tree) and left.data == "number":
            left, right, op = right, left, _FLIPPED.get(str(op), str(op))
        if not (isinstance(left, Tree) and left.data == "name"):
            return None
        if not (isinstance(right, Tree) and right.data == "number"):
            return None
        name, number = str(left.children[0]), str(right.children[0])
        is_primed = name.endswith("'")
        if is_primed and primed:  # next(x' …): an error, reported by the plain route
            return None
        var = self.ctx.variables.get(name.rstrip("'"))
        is_primed = is_primed or primed
        if var is None or not var.is_integer or not self.ctx.allowed(var, is_primed):
            return None
        code = int(number) - (var.low or 0)  # x's bits hold its value minus the minimum
        return _Set(var, is_primed, integers.codes_where(str(op), code, 1 << len(var.bits)))

    def _not_truth_value(self, node: Tree) -> str:
        if node.data == "number":
            value = node.children[0]
            return (
                f"the number {value} is not a truth value; write TRUE or FALSE, "
                f"or compare it, e.g. 'x = {value}'"
            )
        return "an integer expression is not a truth value; compare it with '=', '<', ..."

    def _number(self, node: Tree | Token, primed: bool, todo: list):
        """The _Linear value of an integer-valued node, or _LATER (children scheduled)."""
        if isinstance(node, Token) or node.data in ("true", "false"):
            raise self.ctx.error("a truth value is not a number", _col(node))
        kind = node.data
        if kind == "number":
            return _Linear(constant=int(_token(node, 0)))
        if kind == "name":
            var, is_primed = self.variable(_token(node, 0), primed)
            if not var.is_integer:
                raise self.ctx.error(
                    f"'{var.name}' is a boolean, not an integer; use it as a formula",
                    _col(node),
                )
            tick = "'" if is_primed else ""
            return _Linear(plus=[[b + tick for b in var.bits]], constant=var.low or 0)
        if kind in ("add", "sub"):
            first, steps = _left_spine(node, ("add", "sub"))

            def total(value: _Linear, *terms: _Linear) -> _Linear:
                for (step, _), term in zip(steps, terms, strict=True):
                    value = value.added(term, 1 if step == "add" else -1)
                return value

            parts = [first, *(right for _, right in steps)]
            return self._then(todo, total, [(self._number, p, primed) for p in parts])
        if kind in ("mul", "lsbo"):
            what = "multiplication" if kind == "mul" else "LEASTSIGNIFICANTBITOVERWRITES"
            op = _token(node, 1)
            raise self.ctx.error(f"{what} is not supported; use '+' and '-'", op.column)
        raise self.ctx.error("a formula is not a number; expected an integer expression",
                             _col(node))  # fmt: skip


#: a comparison with its sides swapped
_FLIPPED = {"<": ">", "<=": ">=", ">": "<", ">=": "<="}


@dataclass(frozen=True)
class _Set:
    """The codes of one integer variable (primed or not) at which a sub-formula holds."""

    var: Variable
    primed: bool
    codes: integers.Codes

    def same_variable(self, other: _Set) -> bool:
        return self.var == other.var and self.primed == other.primed

    @property
    def size(self) -> int:
        """How many codes the variable's bits hold."""
        return 1 << len(self.var.bits)

    def formula(self) -> str:
        tick = "'" if self.primed else ""
        return integers.member([b + tick for b in self.var.bits], self.codes)


#: a step's answer when its value comes later, from a _Combine
_LATER = object()


@dataclass(frozen=True)
class _Combine:
    """Replace the last `arity` values computed by `combine` of them."""

    arity: int
    combine: Callable


def _left_spine(node: Tree, kinds) -> tuple[Tree | Token, list[tuple[str, Tree | Token]]]:
    """`((a op1 b) op2 c) …` as a, [(op1, b), (op2, c), …]: long chains without recursion."""
    steps = []
    while isinstance(node, Tree) and node.data in kinds:
        steps.append((node.data, node.children[2]))
        node = node.children[0]
    return node, steps[::-1]


def _listing(variables: dict[str, Variable], most: int = 30) -> str:
    names = list(variables)
    shown = ", ".join(names[:most])
    if not names:
        return "(none declared)"
    return shown + (f", … ({len(names) - most} more)" if len(names) > most else "")
