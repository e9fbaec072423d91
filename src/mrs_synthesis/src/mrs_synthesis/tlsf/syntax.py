"""TLSF syntax: the lexer, the LALR parser of ``tlsf.lark`` and SyFCo's operator precedence.

The grammar lives in ``tlsf.lark`` beside this module. Three things are done here because a
context-free grammar with a regular lexer cannot do them, or cannot do them fast enough for
the 150 kB basic-format files SyFCo writes:

- `TlsfLexer` compiles the grammar's terminals (in lark's order: priority, then length),
  blanks nested ``/* */`` comments, and makes a word a keyword only where SyFCo reserves it:
  ``INFO``/``GLOBAL``/``MAIN`` at the top, ``TITLE`` & co. inside INFO, ``PARAMETERS`` and
  ``DEFINITIONS`` inside GLOBAL, section names inside MAIN, ``enum`` at the start of a
  definition, operator words (``X``, ``AND``, ``IN``, ...) inside the sections. So
  ``Mealy`` is an identifier in a formula and ``Xa`` is an identifier everywhere.
- An expression is parsed as a flat chain (prefix operators, operands, binary operators) and
  grouped by `_group` with SyFCo's Parsec ``buildExpressionParser`` table
  (``Reader/Parser/Expression.hs``), reproduced in `BINARY` and `PREFIX_LEVEL`. Loosest
  first: ``:`` < ``~`` < ``T`` < ``S`` (right) < ``R`` (left) < ``U`` (right) < ``W``
  (right) < ``-> <->`` (right) < ``||`` < ``&&`` < prefix ``! X G F ...`` and big
  ``&&[..]``/``||[..]`` < ``IN`` < comparisons < ``(+)`` < ``(*)`` < ``(-)`` < big set
  operators < ``+ -`` < ``/ %`` (right) < ``*`` < ``SIZEOF MIN MAX SUM PROD``. As in
  Parsec, a prefix operator cannot be the operand of a tighter binary operator without
  parentheses (``a == !b`` is an error).
- Positions: lark's ``propagate_positions`` doubles the parse time, so `Node` carries the
  first and last position of its tokens itself.

`parse_tlsf(source)` returns the `Spec` syntax tree; errors are `SpecErrors` positioned
like the .mrs language's.
"""

from __future__ import annotations

import re
from collections.abc import Container, Iterable, Iterator, Sequence
from functools import lru_cache
from typing import TYPE_CHECKING, Any, Literal, overload

from lark import Lark, Token
from lark.exceptions import UnexpectedInput, UnexpectedToken
from lark.lexer import Lexer

from ..errors import Source, SourceSpan, SpecError, SpecErrors
from ..limits import MAX_DIGITS, MAX_NESTING, too_many_digits

if TYPE_CHECKING:
    from lark.common import LexerConf

# --- syntax tree ------------------------------------------------------------------------

# An INFO entry: (key token, STRING token or list of IDENT tokens).
InfoEntry = tuple[Token, Token | list[Token]]
# A MAIN section: (SIGNAL_SECTION token, [Signal]) or (FORMULA_SECTION token, [Node]); Any:
# by the token's type.
Section = tuple[Token, list[Any]]
# A flat expression chain before `_group`: [prefix* operand (binop prefix* operand)*], the
# prefixes `_Prefix`, the operands `Node`, the binary operators BINOP or COLON tokens; Any:
# by position.
Chain = list[Any]


class Node:
    """An expression node: `kind`, `args` and the span (1-based, end exclusive).

    Kinds and their args: ``num`` (int,), ``ident`` (name,), ``const`` (bool,),
    ``otherwise`` (), ``wild`` (), ``call`` (name, [nodes]), ``index`` (name, node),
    ``set`` ([nodes]), ``range`` (first, second, last), ``size`` (node,),
    ``bin`` (op, left, right, op_line, op_col), ``prefix`` (op, [params], operand,
    op_line, op_col).
    """

    __slots__ = ("kind", "args", "line", "col", "end_line", "end_col")

    def __init__(self, kind: str, args: Sequence[Any], line: int, col: int, end_line: int,
                 end_col: int) -> None:
        self.kind = kind
        self.args = args            # Any: by kind (above)
        self.line = line
        self.col = col
        self.end_line = end_line
        self.end_col = end_col

    def __repr__(self) -> str:
        return f"Node({self.kind!r}, {self.args!r})"


class Spec:
    """A parsed TLSF file: INFO entries, GLOBAL parts and MAIN sections, unevaluated.

    `info`: list of (key token, value) where value is a STRING token or a list of IDENT
    tokens. `parameters`/`definitions`: lists of `Binding` (and `Enum` in definitions).
    `sections`: list of (section token, [Signal] or [Node]).
    """

    def __init__(self, info: list[InfoEntry], parameters: list[Binding],
                 definitions: list[Binding | Enum], sections: list[Section]) -> None:
        self.info = info
        self.parameters = parameters
        self.definitions = definitions
        self.sections = sections


class Binding:
    """``name(params) = body body ...``: a parameter, a constant or a function."""

    def __init__(self, name: Token, params: list[Token] | None, bodies: list[Node]) -> None:
        self.name = name            # IDENT token
        self.params = params        # list of IDENT tokens, or None without parentheses
        self.bodies = bodies        # list of Node


class Enum:
    """``enum Name = V1: 01 V2: 1*, 00 ...``: `values` are (IDENT token, [BITS tokens])."""

    def __init__(self, name: Token, values: list[tuple[Token, list[Token]]]) -> None:
        self.name = name
        self.values = values


class Signal:
    """A declared signal: ``a`` (kind single), ``r[n]`` (bus, size node), ``Color c`` (typed)."""

    def __init__(self, kind: str, name: Token, size: Node | None = None,
                 type_name: Token | None = None) -> None:
        self.kind = kind
        self.name = name            # IDENT token
        self.size = size            # Node for a bus
        self.type_name = type_name  # IDENT token for an enum-typed signal


class _Prefix:
    """A prefix operator inside a flat expression chain (before grouping)."""

    __slots__ = ("op", "params", "line", "col")

    def __init__(self, op: str, params: tuple[Node, ...], line: int, col: int) -> None:
        self.op = op
        self.params = params
        self.line = line
        self.col = col


class SyntaxProblem(Exception):
    """Raised inside the parse with a position; `parse_tlsf` turns it into a `SpecError`."""

    def __init__(self, line: int, col: int, message: str, end_line: int | None = None,
                 end_col: int | None = None) -> None:
        super().__init__(message)
        self.line, self.col, self.end_line, self.end_col = line, col, end_line, end_col
        self.message = message


# --- SyFCo's precedence table -----------------------------------------------------------

# Canonical operator of each binary operator's text (BINOP tokens; COLON is ":").
BINARY_OP = {
    ":": ":", "~": "~", "T": "T", "S": "S", "R": "R", "U": "U", "W": "W",
    "->": "->", "IMPLIES": "->", "<->": "<->", "EQUIV": "<->", "||": "||", "OR": "||",
    "&&": "&&", "AND": "&&", "<-": "IN", "IN": "IN", "ELEM": "IN", "==": "==", "EQ": "==",
    "!=": "!=", "/=": "!=", "NEQ": "!=", ">": ">", "GE": ">", ">=": ">=", "GEQ": ">=",
    "<": "<", "LE": "<", "<=": "<=", "LEQ": "<=", "(+)": "(+)", "CUP": "(+)", "(*)": "(*)",
    "CAP": "(*)", "(-)": "(-)", "(\\)": "(-)", "SETMINUS": "(-)", "+": "+", "PLUS": "+",
    "-": "-", "MINUS": "-", "/": "/", "DIV": "/", "%": "%", "MOD": "%", "*": "*", "MUL": "*",
}
# Level (1 = tightest, as the entries of SyFCo's table) and associativity.
BINARY = {
    "*": (2, "left"), "/": (3, "right"), "%": (3, "right"), "+": (4, "left"),
    "-": (4, "left"), "(-)": (6, "right"), "(*)": (7, "left"), "(+)": (8, "left"),
    "==": (9, "left"), "!=": (9, "left"), ">": (9, "left"), ">=": (9, "left"),
    "<": (9, "left"), "<=": (9, "left"), "IN": (10, "left"), "&&": (12, "left"),
    "||": (13, "left"), "->": (14, "right"), "<->": (14, "right"), "W": (15, "right"),
    "U": (16, "right"), "R": (17, "left"), "S": (18, "right"), "T": (19, "left"),
    "~": (20, "left"), ":": (21, "left"),
}
TOP_LEVEL = 21
# Canonical operator of each prefix: PREFIX tokens by text, bracketed ones by type ("[]").
PREFIX_TEXT = {
    "!": "!", "NOT": "!", "X": "X", "G": "G", "F": "F", "Y": "Y", "H": "H", "O": "O",
    "SIZEOF": "SIZEOF", "SIZE": "SIZE", "MIN": "MIN", "MAX": "MAX", "X[!]": "X",
}
PREFIX_OP = {
    "X_BR": "X[]", "X_BR_STRONG": "X[]", "G_BR": "G[]", "G_BR_STRONG": "G[]",
    "F_BR": "F[]", "F_BR_STRONG": "F[]", "Y_BR": "Y[]", "H_BR": "H[]", "O_BR": "O[]",
    "BIG_AND": "&&[]", "BIG_OR": "||[]", "BIG_SUM": "+[]", "BIG_PROD": "*[]",
    "BIG_CUP": "(+)[]", "BIG_CUP_WORD": "CUP[]", "BIG_CAP": "(*)[]", "BIG_SETMINUS": "(-)[]",
}
PREFIX_LEVEL = {"SIZEOF": 1, "SIZE": 1, "MIN": 1, "MAX": 1, "+[]": 1, "*[]": 1,
                "(+)[]": 5, "CUP[]": 5, "(*)[]": 5, "(-)[]": 5}
LTL_PREFIX_LEVEL = 11


def prefix_level(op: str) -> int:
    return PREFIX_LEVEL.get(op, LTL_PREFIX_LEVEL)


def _group(chain: Chain) -> Node:
    """Group a flat chain [prefix* operand (binop prefix* operand)*] by precedence.

    Recursive in the nesting of the result, which is bounded by MAX_NESTING."""
    pos = 0
    depth = 0

    def operand(max_level: int) -> Node:
        nonlocal pos, depth
        item = chain[pos]
        if isinstance(item, Node):
            pos += 1
            return item
        depth += 1
        if depth > MAX_NESTING:
            raise SyntaxProblem(item.line, item.col, _TOO_DEEP)
        level = prefix_level(item.op)
        if level > max_level:
            raise SyntaxProblem(item.line, item.col,
                                f"`{_show_prefix(item.op)}` binds looser than the operator "
                                "before it; add parentheses")
        ops = []
        while pos < len(chain) and isinstance(chain[pos], _Prefix) \
                and prefix_level(chain[pos].op) == level:
            ops.append(chain[pos])
            pos += 1
        node = expression(level - 1)
        depth -= 1
        for p in reversed(ops):
            node = Node("prefix", (p.op, p.params, node, p.line, p.col),
                        p.line, p.col, node.end_line, node.end_col)
        return node

    def expression(max_level: int) -> Node:
        nonlocal pos, depth
        left = operand(max_level)
        while pos < len(chain):
            tok = chain[pos]
            op = BINARY_OP[tok]
            level, assoc = BINARY[op]
            if level > max_level:
                break
            pos += 1
            depth += 1
            if depth > MAX_NESTING:
                raise SyntaxProblem(tok.line, tok.column, _TOO_DEEP)
            right = expression(level - 1 if assoc == "left" else level)
            depth -= 1
            left = Node("bin", (op, left, right, tok.line, tok.column),
                        left.line, left.col, right.end_line, right.end_col)
        return left

    return expression(TOP_LEVEL)


_TOO_DEEP = f"expression nested too deeply (more than {MAX_NESTING} levels)"
# Chains of these operators (`a && b && c`) are one level deep: the evaluator folds them.
CHAIN_OPS = frozenset(("&&", "||", "+", "*", "(+)", "(*)"))


def too_deep(node: Node) -> Node | None:
    """The first node of expression `node` nested deeper than MAX_NESTING, or None
    (iterative; a chain of one operator of CHAIN_OPS counts as one level)."""
    stack = [(node, 1)]
    while stack:
        n, d = stack.pop()
        if d > MAX_NESTING:
            return n
        for child in _subnodes(n):
            same = n.kind == "bin" and n.args[0] in CHAIN_OPS and child.kind == "bin" \
                and child.args[0] == n.args[0]
            stack.append((child, d if same else d + 1))
    return None


def _subnodes(n: Node) -> Iterator[Node]:
    for a in n.args:
        if isinstance(a, Node):
            yield a
        elif isinstance(a, (list, tuple)):
            yield from (b for b in a if isinstance(b, Node))


def _show_prefix(op: str) -> str:
    return op[:-2] + "[...]" if op.endswith("[]") else op


# --- the tree builder (lark calls it during the LALR parse) -------------------------------

def _tok_node(kind: str, args: tuple[Any, ...], tok: Token) -> Node:
    return Node(kind, args, tok.line, tok.column, tok.end_line, tok.end_column)  # type: ignore[arg-type]  # a lexed token has its position


def _nodes(children: Iterable[object]) -> list[Node]:
    return [c for c in children if isinstance(c, Node)]


class _Builder:
    """Callbacks named after the grammar's rules; each gets the rule's children."""

    def start(self, children: list[Any]) -> Spec:
        info = children[0]
        glob = children[1] if len(children) == 3 else None
        main = children[-1]
        params: list[Binding] = []
        defs: list[Binding | Enum] = []
        for kind, items in glob or ():
            (params if kind == "parameters" else defs).extend(items)
        return Spec(info, params, defs, main)

    def info(self, children: list[Any]) -> list[InfoEntry]:
        return [c for c in children if isinstance(c, tuple)]

    def info_string(self, children: list[Token]) -> InfoEntry:
        return (children[0], children[2])

    def info_words(self, children: list[Any]) -> InfoEntry:
        return (children[0], [c for c in children[2:] if isinstance(c, Token) and c.type == "IDENT"])

    def global_block(self, children: list[Any]) -> list[tuple[str, list[Binding | Enum]]]:
        return [c for c in children if isinstance(c, tuple)]

    def parameters(self, children: list[Any]) -> tuple[str, list[Binding]]:
        return ("parameters", [c for c in children if isinstance(c, Binding)])

    def definitions(self, children: list[Any]) -> tuple[str, list[Binding | Enum]]:
        return ("definitions", [c for c in children if isinstance(c, (Binding, Enum))])

    def binding(self, children: list[Any]) -> Binding:
        params = children[1]
        return Binding(children[0], params, _nodes(children[3:]))

    def params(self, children: list[Token | None]) -> list[Token]:
        return [c for c in children if isinstance(c, Token) and c.type == "IDENT"]

    def enum(self, children: list[Any]) -> Enum:
        return Enum(children[1], [c for c in children[3:] if isinstance(c, tuple)])

    def enum_value(self, children: list[Token]) -> tuple[Token, list[Token]]:
        return (children[0], [c for c in children[2:] if c.type == "BITS"])

    def main(self, children: list[Any]) -> list[Section]:
        return [c for c in children if isinstance(c, tuple)]

    def signal_section(self, children: list[Any]) -> Section:
        return (children[0], [c for c in children[2:] if isinstance(c, Signal)])

    def formula_section(self, children: list[Any]) -> Section:
        return (children[0], _nodes(children[2:]))

    def single(self, children: list[Token]) -> Signal:
        return Signal("single", children[0])

    def bus(self, children: list[Any]) -> Signal:
        return Signal("bus", children[0], size=children[2])

    def typed(self, children: list[Token]) -> Signal:
        return Signal("typed", children[1], type_name=children[0])

    def expr(self, children: list[Chain]) -> Node:
        chain = children[0]
        return chain[0] if len(chain) == 1 else _group(chain)

    def chain(self, children: list[Any]) -> Chain:
        if len(children) == 1:
            return children[0]
        chain = children[0]
        chain.append(children[1])
        chain.extend(children[2])
        return chain

    def operand(self, children: list[Any]) -> Chain:
        if len(children) == 1:
            return children
        first, rest = children
        if not isinstance(first, _Prefix):
            first = _Prefix(PREFIX_TEXT[first], (), first.line, first.column)
        rest.insert(0, first)
        return rest

    def indexed(self, children: list[Any]) -> _Prefix:
        tok = children[0]
        return _Prefix(PREFIX_OP[tok.type], tuple(_nodes(children[1:])), tok.line, tok.column)

    def paren(self, children: list[Any]) -> Node:
        inner, lpar, rpar = children[1], children[0], children[2]
        return Node(inner.kind, inner.args, lpar.line, lpar.column, rpar.end_line, rpar.end_column)

    def set_explicit(self, children: list[Any]) -> Node:
        first, last = children[0], children[-1]
        return Node("set", _nodes(children), first.line, first.column, last.end_line, last.end_column)

    def set_range(self, children: list[Any]) -> Node:
        first, last = children[0], children[-1]
        return Node("range", tuple(_nodes(children)), first.line, first.column,
                    last.end_line, last.end_column)

    def set_size(self, children: list[Any]) -> Node:
        first, last = children[0], children[-1]
        return Node("size", (children[1],), first.line, first.column, last.end_line, last.end_column)

    def const(self, children: list[Token]) -> Node:
        return _tok_node("const", (children[0] == "true",), children[0])

    def otherwise(self, children: list[Token]) -> Node:
        return _tok_node("otherwise", (), children[0])

    def wild(self, children: list[Token]) -> Node:
        return _tok_node("wild", (), children[0])

    def number(self, children: list[Token]) -> Node:
        tok = children[0]
        if too_many_digits(tok):
            raise SyntaxProblem(tok.line, tok.column,  # type: ignore[arg-type]  # a lexed token has its position
                                f"a number of {len(tok)} digits; numbers have at most {MAX_DIGITS}",
                                tok.end_line, tok.end_column)
        return _tok_node("num", (int(tok),), tok)

    def ident(self, children: list[Token]) -> Node:
        return _tok_node("ident", (str(children[0]),), children[0])

    def call(self, children: list[Any]) -> Node:
        name, last = children[0], children[-1]
        return Node("call", (str(name), _nodes(children[2:])), name.line, name.column,
                    last.end_line, last.end_column)

    def index(self, children: list[Any]) -> Node:
        name, last = children[0], children[-1]
        return Node("index", (str(name), children[2]), name.line, name.column,
                    last.end_line, last.end_column)


# --- the lexer ----------------------------------------------------------------------------

# Keyword terminals allowed only at one nesting level (depth of braces) and block.
_TOP_WORDS = {"KW_INFO", "KW_GLOBAL", "KW_MAIN"}
# By the keyword that opened the brace (None: a brace after no keyword).
_LEVEL1_WORDS: dict[str | None, set[str]] = {
    "KW_INFO": {"INFO_KEY"}, "KW_GLOBAL": {"KW_PARAMETERS", "KW_DEFINITIONS"},
    "KW_MAIN": {"SIGNAL_SECTION", "FORMULA_SECTION"}}
_CONTEXT_WORDS = _TOP_WORDS | {"INFO_KEY", "KW_PARAMETERS", "KW_DEFINITIONS",
                               "SIGNAL_SECTION", "FORMULA_SECTION", "KW_ENUM"}
_NOT_WORDS = {"IDENT", "NUMBER", "BITS", "STRING"}
_SPACES = re.compile(r"\s*")
_TRACKED = _CONTEXT_WORDS | {"LBRACE", "RBRACE", "SEMICOLON"}
# lark's Token constructor without the keyword-argument shim of Token.__new__
_new_token = getattr(Token, "_future_new", None) or Token


# `_start_chars` reads a documented subset of `re`'s syntax itself (Python's own regex
# parser, `re._parser`, is internal API): a top-level alternation, possibly inside one
# non-capturing group ``(?:...)``, whose branches each start with a literal character, an
# escaped non-alphanumeric character (``\(``) or a positive character class of such
# characters and ranges (``[A-Za-z_@]``), not followed by ``?``, ``*`` or ``{``. That is
# what lark writes for this grammar's terminals. Anything else (``\s``, ``(?i:``, ``[^``,
# a group with a quantifier, an empty branch, ...) gives None: the terminal is then tried
# at every character, which is always correct, only slower.
_REGEX_SPECIAL = frozenset("()[]{}?*+|^$.\\")


def _start_chars(regex: str) -> set[str] | None:
    """The characters a match of `regex` can start with, or None when any (or unknown)."""
    branches = _top_branches(regex)
    if branches is None:
        return None
    chars: set[str] = set()
    for branch in branches:
        sub = _branch_start(branch)
        if sub is None:
            return None
        chars |= sub
    return chars


def _top_branches(regex: str) -> list[str] | None:
    """The branches of `regex`'s top-level ``|``, or None when its brackets do not close."""
    branches: list[str] = []
    start, depth, i = 0, 0, 0
    while i < len(regex):
        ch = regex[i]
        if ch == "[":
            end = _class_end(regex, i)
            if end is None:
                return None
            i = end
            continue
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
            if depth < 0:
                return None
        elif ch == "|" and depth == 0:
            branches.append(regex[start:i])
            start = i + 1
        i += 2 if ch == "\\" else 1
    return None if depth else branches + [regex[start:]]


def _class_end(regex: str, i: int) -> int | None:
    """The index after the character class that opens at `i` (a first ``]`` is literal)."""
    j = i + 1
    j += regex[j:j + 1] == "^"
    j += regex[j:j + 1] == "]"
    while j < len(regex):
        if regex[j] == "]":
            return j + 1
        j += 2 if regex[j] == "\\" else 1
    return None


def _branch_start(branch: str) -> set[str] | None:
    """The start characters of one branch of an alternation (see `_start_chars`), or None."""
    if branch.startswith("(?:"):
        # the group must span the whole branch: the branch balances, and so does its inside
        # (else the group closes before the last `)`)
        spans = _top_branches(branch) is not None and _top_branches(branch[3:-1]) is not None
        return _start_chars(branch[3:-1]) if spans else None
    if branch.startswith("["):
        chars, end = _class_chars(branch)
    else:
        char, end = _literal(branch, 0)
        chars = None if char is None else {char}
    if chars is None or branch[end:end + 1] in ("?", "*", "{"):
        return None
    return chars


def _literal(text: str, i: int, special: Container[str] = _REGEX_SPECIAL) -> tuple[str | None, int]:
    """(character, index after) of the literal at `i`: a character not in `special` or an
    escaped non-alphanumeric one; (None, i) for anything else."""
    ch = text[i:i + 1]
    if ch == "\\":
        nxt = text[i + 1:i + 2]
        if nxt and not (nxt.isascii() and nxt.isalnum()):
            return nxt, i + 2
        return None, i
    if ch and ch not in special:
        return ch, i + 1
    return None, i


def _class_chars(branch: str) -> tuple[set[str] | None, int]:
    """(set of characters, index after) of the class that opens `branch`, or (None, 0)."""
    end = _class_end(branch, 0)
    if end is None or branch[1:2] == "^":
        return None, 0
    chars: set[str] = set()
    i = 1
    while i < end - 1:
        if branch[i] == "[" or (branch[i] in "&~|-" and branch[i + 1:i + 2] == branch[i]):
            return None, 0          # a nested set or a set operation (FutureWarning in re)
        lo, i = (branch[i], i + 1) if i == 1 and branch[i] == "]" else _literal(branch, i, "\\]")
        if lo is None:
            return None, 0
        if branch[i] == "-" and i + 1 < end - 1:
            hi, i = _literal(branch, i + 1, "\\]")
            if hi is None or hi < lo:
                return None, 0
            chars.update(chr(c) for c in range(ord(lo), min(ord(hi), 127) + 1))
        else:
            chars.add(lo)
    return chars, end


class TlsfLexer(Lexer):
    """The grammar's terminals plus nested comments and context-dependent keywords."""

    def __init__(self, lexer_conf: LexerConf) -> None:
        terminals = sorted(lexer_conf.terminals,
                           key=lambda t: (-t.priority, -t.pattern.max_width,
                                          -len(t.pattern.value), t.name))
        self._word_terminals: list[tuple[str, re.Pattern[str]]] = []
        ordered: list[tuple[str, str]] = []
        for t in terminals:
            if t.name == "BITS":
                self._bits = re.compile(t.pattern.to_regexp())
                continue
            ordered.append((t.name, t.pattern.to_regexp()))
            if t.name not in _NOT_WORDS:
                self._word_terminals.append((t.name, re.compile(t.pattern.to_regexp())))
        # One alternation per first character, keeping lark's order (a long alternation
        # tried from the start for every token is several times slower).
        space = [("_SPACE", r"\s+|//[^\n]*"), ("_COMMENT", r"/\*")] + ordered
        firsts = [(name, rx, _start_chars(rx)) for name, rx in space]
        self._by_char: dict[str, re.Pattern[str]] = {}
        for code in range(128):
            c = chr(code)
            alts = [f"(?P<{name}>{rx})" for name, rx, first in firsts
                    if first is None or c in first]
            if alts:
                self._by_char[c] = re.compile("|".join(alts))
        self._master = re.compile("|".join(f"(?P<{name}>{rx})" for name, rx in space))
        self._keyword_of: dict[str, str | None] = {}

    def keyword(self, word: str) -> str | None:
        """The keyword terminal `word` would be, or None (cached)."""
        kw = self._keyword_of.get(word, "")     # "" (no terminal's name): not looked up yet
        if kw == "":
            kw = next((name for name, rx in self._word_terminals if rx.fullmatch(word)), None)
            self._keyword_of[word] = kw
        return kw

    # lark wraps a Lexer without `__future_interface__` (its interface 0) and calls it with
    # the whole text, not with the (lexer_state, parser_state) of the base class
    def lex(self, text: str) -> Iterator[Token]:  # type: ignore[override]
        return _LexRun(self, text).tokens()


class TlsfExpressionLexer(TlsfLexer):
    """`TlsfLexer` for a lone expression: operator words are keywords from the start."""

    def lex(self, text: str) -> Iterator[Token]:  # type: ignore[override]  # interface 0, as above
        run = _LexRun(self, text)
        run.openers = ["KW_MAIN", "FORMULA_SECTION"]
        return run.tokens()


class _LexRun:
    """One pass of `TlsfLexer` over a text, with the keyword context."""

    def __init__(self, lexer: TlsfLexer, text: str) -> None:
        self.lexer = lexer
        self.text = text
        self.line = 1
        self.line_start = 0
        self.openers: list[str | None] = []     # for each open brace, the keyword before it
        self.last_kw: str | None = None
        self.enum_mode = False
        self.want_bits = False
        self.item_start = False

    def _kind_of_word(self, word: str) -> str:
        kw = self.lexer.keyword(word)
        if kw is None:
            return "IDENT"
        depth = len(self.openers)
        if kw in _TOP_WORDS:
            return kw if depth == 0 else "IDENT"
        if kw in _CONTEXT_WORDS:
            if depth == 1 and kw in _LEVEL1_WORDS.get(self.openers[0], ()):
                return kw
            if kw == "KW_ENUM" and depth == 2 and self.openers[1] == "KW_DEFINITIONS" \
                    and self.item_start:
                return kw
            return "IDENT"
        return kw if depth >= 2 else "IDENT"

    def _advance_lines(self, start: int, value: str) -> None:
        n = value.count("\n")
        if n:
            self.line += n
            self.line_start = start + value.rfind("\n") + 1

    def _skip_comment(self, start: int) -> int:
        depth, pos, text = 0, start, self.text
        while True:
            opening = text.find("/*", pos)
            closing = text.find("*/", pos)
            if closing < 0:
                raise SyntaxProblem(self.line, start - self.line_start + 1, "unterminated comment")
            if 0 <= opening < closing:
                depth += 1
                pos = opening + 2
            else:
                depth -= 1
                pos = closing + 2
                if depth == 0:
                    return pos

    def _make(self, kind: str, value: str, start: int) -> Token:
        col = start - self.line_start + 1
        line = self.line
        if kind == "STRING":
            self._advance_lines(start, value)
        end = start + len(value)
        return _new_token(kind, value, start, line, col, self.line, end - self.line_start + 1, end)

    def tokens(self) -> Iterator[Token]:
        text, by_char, pos, n = self.text, self.lexer._by_char, 0, len(self.text)
        master, track, make = self.lexer._master, self._track, self._make
        while pos < n:
            if self.want_bits:
                m = _SPACES.match(text, pos)
                self._advance_lines(pos, m.group())  # type: ignore[union-attr]  # \s* always matches
                pos = m.end()  # type: ignore[union-attr]  # as above
                b = self.lexer._bits.match(text, pos)
                self.want_bits = False
                if pos >= n:                # the text ends where bits were due
                    break
                if b:
                    yield make("BITS", b.group(), pos)
                    pos = b.end()
                    continue
            m = by_char.get(text[pos], master).match(text, pos)
            if m is None:
                col = pos - self.line_start + 1
                raise SyntaxProblem(self.line, col, f"unexpected character `{text[pos]}`")
            kind: str = m.lastgroup  # type: ignore[assignment]  # every alternative is a named group
            if kind == "_SPACE":
                value = m.group()
                if "\n" in value:
                    self._advance_lines(pos, value)
                pos = m.end()
                continue
            if kind == "_COMMENT":
                end = self._skip_comment(pos)
                self._advance_lines(pos, text[pos:end])
                pos = end
                continue
            value = m.group()
            if kind == "IDENT":
                kind = self._kind_of_word(value)
            yield make(kind, value, pos)
            if kind in _TRACKED or self.enum_mode:
                track(kind)
            else:
                self.item_start = False
            pos = m.end()

    def _track(self, kind: str) -> None:
        """Update the keyword context after a token of type `kind`."""
        depth = len(self.openers)
        if kind in _CONTEXT_WORDS:
            self.last_kw = kind
            if kind == "KW_ENUM":
                self.enum_mode = True
        self.item_start = False
        if kind == "LBRACE":
            self.openers.append(self.last_kw if depth < 2 else "LBRACE")
            self.item_start = len(self.openers) == 2
        elif kind == "RBRACE":
            if self.openers:
                self.openers.pop()
            if len(self.openers) < 2:
                self.enum_mode = False
        elif kind == "SEMICOLON" and depth == 2:
            self.item_start = True
            self.enum_mode = False
        elif self.enum_mode and kind in ("COLON", "COMMA"):
            self.want_bits = True


# --- the parse boundary -------------------------------------------------------------------

@lru_cache(maxsize=2)
def grammar(start: str = "start") -> Lark:
    """The TLSF LALR parser for the rule `start` (built once per process).

    ``cache=True``: lark keeps the analysed grammar in a per-user file of the temporary
    directory, keyed by the grammar, the options and lark's version, so a run loads the
    tables (0.04 s) instead of computing them (0.2-0.5 s of every TLSF file's start-up).
    """
    lexer = TlsfLexer if start == "start" else TlsfExpressionLexer
    return Lark.open("tlsf.lark", rel_to=__file__, parser="lalr", lexer=lexer, start=start,
                     transformer=_Builder(), maybe_placeholders=True, cache=True)


_SHOW = {
    "SEMICOLON": "`;`", "RBRACE": "`}`", "LBRACE": "`{`", "LPAR": "`(`", "RPAR": "`)`",
    "LSQB": "`[`", "RSQB": "`]`", "COMMA": "`,`", "EQUAL": "`=`", "COLON": "`:`",
    "IDENT": "an identifier", "STRING": "a string", "NUMBER": "a number", "BITS": "bits (0, 1, *)",
    "KW_INFO": "INFO", "KW_GLOBAL": "GLOBAL", "KW_MAIN": "MAIN", "KW_PARAMETERS": "PARAMETERS",
    "KW_DEFINITIONS": "DEFINITIONS", "KW_ENUM": "enum",
    "INFO_KEY": "TITLE, DESCRIPTION, SEMANTICS, TARGET or TAGS",
    "SIGNAL_SECTION": "INPUTS or OUTPUTS",
    "FORMULA_SECTION": "a section (INITIALLY, PRESET, REQUIRE, ASSUME, ASSERT, GUARANTEE, ...)",
    "$END": "the end of the file",
}
_EXPRESSION_START = {"IDENT", "NUMBER", "LPAR", "LBRACE", "BAR", "TRUE", "FALSE", "PREFIX"}


def _expected_text(expected: Iterable[str]) -> str:
    names = set(expected)
    parts = []
    if _EXPRESSION_START <= names:
        parts.append("an expression")
        names -= set(PREFIX_OP) | _EXPRESSION_START | {"OTHERWISE", "WILD", "X_STRONG"}
    if "BINOP" in names:
        parts.append("an operator")
        names -= {"BINOP", "COLON"}
    parts.extend(sorted(_SHOW.get(n, n) for n in names))
    if len(parts) > 1:
        return "one of " + ", ".join(parts[:-1]) + " or " + parts[-1]
    return parts[0] if parts else "something else"


def _show_token(tok: Token) -> str:
    if tok.type == "$END":
        return "end of file"
    return f"`{tok}`"


@overload
def parse_tlsf(source: Source, start: Literal["start"] = "start") -> Spec: ...
@overload
def parse_tlsf(source: Source, start: Literal["expr"]) -> Node: ...
def parse_tlsf(source: Source, start: str = "start") -> Spec | Node:
    """The `Spec` of a `Source` (or the `Node` with start="expr"); errors are `SpecErrors`."""
    try:
        # the tree builder runs inside the parse: its result, not lark's Tree
        tree: Spec | Node = grammar(start).parse(source.text)  # type: ignore[assignment]
        _check_depth(tree)
        return tree
    except SyntaxProblem as p:
        span = SourceSpan(source.path, p.line, p.col, p.end_line, p.end_col)
        raise SpecErrors([SpecError.at(source, span, p.message)]) from None
    except UnexpectedToken as e:
        tok = e.token
        if tok.type == "$END" or tok.line is None or tok.line < 0:
            span = source.end_span()
        else:
            span = SourceSpan(source.path, tok.line, tok.column, tok.end_line, tok.end_column)
        message = f"unexpected {_show_token(tok)}; expected {_expected_text(e.expected)}"
        raise SpecErrors([SpecError.at(source, span, message)]) from None
    except UnexpectedInput as e:
        span = SourceSpan(source.path, max(e.line, 1), max(e.column, 1))
        raise SpecErrors([SpecError.at(source, span, "syntax error")]) from None


def _check_depth(tree: Spec | Node) -> None:
    """SyntaxProblem at the first expression node nested deeper than MAX_NESTING."""
    if isinstance(tree, Node):
        roots = [tree]
    else:
        roots = [body for b in tree.parameters + tree.definitions for body in getattr(b, "bodies", ())]
        roots += [s.size for _, items in tree.sections for s in items
                  if isinstance(s, Signal) and s.size is not None]
        roots += [n for _, items in tree.sections for n in items if isinstance(n, Node)]
    for root in roots:
        deep = too_deep(root)
        if deep is not None:
            raise SyntaxProblem(deep.line, deep.col, _TOO_DEEP)


def parse_expression(text: str, path: str = "<string>") -> Node:
    """One TLSF expression, grouped (for tests and tools); errors are `SpecErrors`."""
    return parse_tlsf(Source(text, path), start="expr")
