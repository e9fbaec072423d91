"""Syntax-error recovery for the .mrs parser: every syntax mistake of a file in one run.

lark calls `Recovery.on_error` (its ``on_error`` hook of `Lark.parse`, LALR only) with the
interactive parser stopped at the unexpected token or character. The error is described
(`syntax_errors.describe`: the friendly message) and recorded; then the parser is repaired
so that it can go on, in the order a yacc-style parser tries (Aho, Lam, Sethi, Ullman,
*Compilers*, 2nd ed., Sect. 4.8.3, phrase-level and panic-mode recovery):

1. *the end of the file*: close what is open (`)`, `;`, `}`, or a `true` operand) until
   the file may end;
2. *one missing token*: insert a `;`, `)` or a `true` operand before the unexpected
   token when the parser then accepts it and the two tokens after it (a missing `;`, an
   unclosed `(`, `a -> ;`);
3. *a `main` inside a block* (where it reads as a section's name): close the open block,
   reported as a missing `}`;
4. *panic*: skip the rest of the statement (through its `;`, up to a `}`, `main` or `map`;
   at the top level, a whole `NAME { ... }`), and pop the parser's stacks back to a state
   where a statement, a section or a block may start.

An error reported at the very token where a repair stopped (the end of the file after
closing it, a `}` where skipping stopped) is a consequence of that repair, not a mistake of
its own, and is not recorded. Statements skipped in panic mode are absent
from the tree; a repaired statement is kept (with its inserted tokens), so that its names
are still checked. At most `MAX_SYNTAX_ERRORS` are recorded; then parsing stops.
"""

from __future__ import annotations

from copy import copy
from typing import TYPE_CHECKING

from lark import Token
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken
from lark.parsers.lalr_analysis import Shift

from . import syntax_errors

if TYPE_CHECKING:
    from lark.parsers.lalr_interactive_parser import InteractiveParser

    from ..errors import Source, SpecError

MAX_SYNTAX_ERRORS = 100
MAX_REPAIRS = 1000                   # on_error calls of one parse (a bound, never reached)
INSERTIONS = (("SEMICOLON", ";"), ("RPAR", ")"), ("TRUE", "true"))
CLOSERS = (("RPAR", ")"), ("SEMICOLON", ";"), ("RBRACE", "}"), ("TRUE", "true"))
KEYWORDS = ("MAIN", "MAP")
LOOKAHEAD = 2                        # tokens after the unexpected one a repair must accept
# (1) lark types the positions of tokens and errors, and the lexer's state, Optional; those
# of the parse that called on_error are set. (2) lark calls on_error with an UnexpectedToken
# or an UnexpectedCharacters.


class Recovery:
    """The state of recovery during one parse of `source`; `errors` are the `SpecError`s."""

    def __init__(self, source: Source, start: str = "start") -> None:
        self.source = source
        self.start = start
        self.errors: list[SpecError] = []
        self.calls = 0
        self.quiet_at: int | None = None            # char offset of the token where a repair resumed
        self.gave_up = False
        self.skipped: list[tuple[int, int]] = []  # (start, end) char offsets of text left out of the tree

    # --- lark's hook ---------------------------------------------------------------------
    def on_error(self, exc: UnexpectedInput) -> bool:
        """Record `exc` (unless it follows from the previous repair) and repair the parser;
        True to go on, False to stop (lark then raises `exc`)."""
        self.calls += 1
        if len(self.errors) >= MAX_SYNTAX_ERRORS or self.calls > MAX_REPAIRS:
            self.gave_up = True
            return False
        pos = _error_pos(exc, self.source)
        keyword = _keyword_read_as_name(exc)
        if keyword is not None:
            return self._unclosed_block(exc, keyword)
        if pos != self.quiet_at:
            self.errors.append(syntax_errors.describe(exc, self.source, self.start))
        if len(self.errors) >= MAX_SYNTAX_ERRORS or self.calls > MAX_REPAIRS:
            self.gave_up = True
            return False
        ip = exc.interactive_parser
        try:
            if isinstance(exc, UnexpectedCharacters):
                return self._panic(ip, exc.pos_in_stream + 1, None)  # type: ignore[operator]  # (1)
            return self._repair(ip, exc.token)  # type: ignore[attr-defined]  # (2)
        except UnexpectedInput:        # a repair the parser refused: stop here
            self.gave_up = True
            return False

    # --- the repairs ---------------------------------------------------------------------
    def _repair(self, ip: InteractiveParser, token: Token) -> bool:
        if token.type == "$END":
            return self._close(ip, token, "$END")
        if token.type not in KEYWORDS and not _glued_name_before(ip):
            for kind, text in INSERTIONS:
                if self._insertion_works(ip, token, kind, text):
                    ip.feed_token(Token.new_borrow_pos(kind, text, token))
                    ip.feed_token(token)
                    self.quiet_at = None
                    return True
        if token.type in KEYWORDS:
            self._drop_statement(ip, token.start_pos, token.start_pos)  # type: ignore[arg-type]  # (1)
            if self._close(ip, token, token.type):
                ip.feed_token(token)
                return True
            return False
        if token.type == "SEMICOLON":          # a stray or misplaced `;`: drop it
            self._drop_statement(ip, token.end_pos, token.start_pos)  # type: ignore[arg-type]  # (1)
            self.quiet_at = None
            return True
        if token.type == "RBRACE":
            self._drop_statement(ip, token.start_pos, token.start_pos)  # type: ignore[arg-type]  # (1)
            if "RBRACE" in _accepts(ip):
                ip.feed_token(token)
            self.quiet_at = None               # an unbalanced `}` is dropped
            return True
        return self._panic(ip, token.end_pos, token)  # type: ignore[arg-type]  # (1)

    def _unclosed_block(self, exc: UnexpectedInput, keyword: Token) -> bool:
        """`main R2` where a section may start reads as a section `main` followed by an
        unexpected `R2`: the block before it is not closed. Report that at `keyword`,
        close the block, and go on with `keyword` read as the keyword it is."""
        ip = exc.interactive_parser
        self.errors.append(syntax_errors.unclosed_block(self.source, keyword))
        ps = ip.parser_state
        ps.state_stack.pop()
        ps.value_stack.pop()
        kind = keyword.upper()
        if not self._close(ip, keyword, kind):
            return False
        ip.feed_token(Token.new_borrow_pos(kind, str(keyword), keyword))
        if isinstance(exc, UnexpectedCharacters):
            return True
        try:
            ip.feed_token(exc.token)  # type: ignore[attr-defined]  # (2)
        except UnexpectedToken:
            return self._repair(ip, exc.token)  # type: ignore[attr-defined]  # (2)
        return True

    def _insertion_works(self, ip: InteractiveParser, token: Token, kind: str, text: str) -> bool:
        """Whether inserting `kind` before `token` lets the parser read `token` and the
        LOOKAHEAD tokens after it (simulated on the parse table: `ip` is unchanged)."""
        choices = _choices(ip)
        if kind not in choices or (kind == "TRUE" and "RBRACE" in choices):
            return False               # `true` only as a missing operand, not as an item
        trial = _Simulation(ip)
        if not (trial.feed(kind) and trial.feed(token.type)):
            return False
        lexer = copy(ip.lexer_thread)
        try:
            for n, following in enumerate(lexer.lex(trial)):
                if not trial.feed(following.type):
                    return False
                if n + 1 >= LOOKAHEAD:
                    break
        except UnexpectedInput:
            return False
        return True

    def _close(self, ip: InteractiveParser, token: Token, wanted: str) -> bool:
        """Feed closers (`CLOSERS`, borrowing `token`'s position) until the parser accepts
        a `wanted` token; False when it cannot."""
        for _ in range(4 * len(self.source.text) + 16):
            accepted = _accepts(ip)
            if wanted in accepted:
                self.quiet_at = _token_pos(token, self.source)
                return True
            for kind, text in CLOSERS:
                if kind in accepted:
                    ip.feed_token(Token.new_borrow_pos(kind, text, token))
                    break
            else:
                return False
        return False

    def _panic(self, ip: InteractiveParser, pos: int, token: Token | None) -> bool:
        """Skip from char offset `pos` to the end of the statement and pop the parser back
        to where a statement may start."""
        text = self.source.text
        end, resume = _statement_end(text, pos)
        state = ip.lexer_thread.state
        if end > state.line_ctr.char_pos:  # type: ignore[union-attr]  # (1)
            state.line_ctr.feed(text[state.line_ctr.char_pos:end])  # type: ignore[union-attr]  # (1)
        self._drop_statement(ip, end, token.start_pos if token is not None else pos - 1)  # type: ignore[arg-type]  # (1)
        # an error at a `}`, `main` or `map` where skipping stopped follows from the skip;
        # one at the statement after a `;` is a mistake of its own
        self.quiet_at = resume if resume == end else None
        return True

    def _drop_statement(self, ip: InteractiveParser, end: int, first: int) -> None:
        """Pop the statement being read (`_pop_to_statement`) and record the text from its
        start (else from char offset `first`) to char offset `end` as skipped."""
        start = _statement_start(self.source.text, ip)
        start = first if start is None else min(start, first)
        _pop_to_statement(ip)
        if start is not None and end > start:
            self.skipped.append((start, end))


def _glued_name_before(ip: InteractiveParser) -> bool:
    """Whether the token just read is a name like `FG` or `XX` (glued prefix operators,
    `syntax_errors`): then the statement is skipped rather than split at a `;`."""
    values = ip.parser_state.value_stack
    last = values[-1] if values else None
    return isinstance(last, Token) and last.type == "NAME" and (
        len(str(last)) >= 2 and set(str(last)) <= set("XGF") and str(last) != "GF")


def _keyword_read_as_name(exc: UnexpectedInput) -> Token | None:
    """The NAME token `main` just shifted where a section name may stand, when
    the error follows it; else None."""
    ip = getattr(exc, "interactive_parser", None)
    if ip is None:
        return None
    values = ip.parser_state.value_stack
    last = values[-1] if values else None
    if not (isinstance(last, Token) and last.type == "NAME" and str(last) == "main"):
        return None
    if isinstance(exc, UnexpectedToken) and exc.token.type == "LBRACE":
        return None                    # `main { ... }`: a section called main, a name error
    return last


class _Simulation:
    """The LALR automaton of `ip` run on token types only (no tree is built, so nothing
    of `ip` is shared or changed); `position` is its state, as the contextual lexer reads
    it."""

    def __init__(self, ip: InteractiveParser) -> None:
        self.states = ip.parser_state.parse_conf.parse_table.states
        self.stack = list(ip.parser_state.state_stack)

    @property
    def position(self) -> int:
        return self.stack[-1]

    def feed(self, kind: str) -> bool:
        """Shift `kind` (reducing first as the table says); False when it is an error."""
        while True:
            entry = self.states[self.stack[-1]].get(kind)
            if entry is None:
                return False
            action, arg = entry
            if action is Shift:
                self.stack.append(arg)
                return True
            size = len(arg.expansion)
            if size:
                del self.stack[-size:]
            goto = self.states[self.stack[-1]].get(arg.origin.name)
            if goto is None:
                return False
            self.stack.append(goto[1])


def _accepts(ip: InteractiveParser) -> set[str]:
    """The terminals `ip` can read next (`InteractiveParser.accepts` without its copies)."""
    out: set[str] = set()
    for kind in _choices(ip):
        if kind.isupper() and (kind == "$END" and _ends(ip) or _Simulation(ip).feed(kind)):
            out.add(kind)
    return out


def _ends(ip: InteractiveParser) -> bool:
    """Whether the file may end here."""
    sim = _Simulation(ip)
    for _ in range(10000):
        entry = sim.states[sim.stack[-1]].get("$END")
        if entry is None:
            return False
        action, rule = entry
        if action is Shift:
            return True
        size = len(rule.expansion)
        if size:
            del sim.stack[-size:]
        goto = sim.states[sim.stack[-1]].get(rule.origin.name)
        if goto is None:
            return rule.origin.name.startswith("$") or len(sim.stack) == 1
        sim.stack.append(goto[1])
    return False


def _choices(ip: InteractiveParser) -> dict[str, tuple[object, object]]:
    return ip.parser_state.parse_conf.parse_table.states[ip.parser_state.position]


def _statement_start(text: str, ip: InteractiveParser) -> int | None:
    """The char offset where the statement being read begins: the first token on the
    parser's stack above the state `_pop_to_statement` returns to (None: none)."""
    ps = ip.parser_state
    table = ps.parse_conf.parse_table.states
    k = len(ps.state_stack)
    while k > 1:
        choices = table[ps.state_stack[k - 1]]
        if "RBRACE" in choices or "MAIN" in choices:
            break
        k -= 1
    values = ps.value_stack[k - 1:]
    for v in values:
        pos = getattr(v, "start_pos", None)
        if pos is None:
            meta = getattr(v, "meta", None)
            pos = getattr(meta, "start_pos", None) if meta is not None and not meta.empty else None
        if pos is not None:
            return pos
    return None


def _pop_to_statement(ip: InteractiveParser) -> None:
    """Pop the parser's stacks until its state may begin a statement or a section (it
    accepts `}`) or a block (the top level); modifies `ip`."""
    ps = ip.parser_state
    while len(ps.state_stack) > 1:
        choices = _choices(ip)
        if "RBRACE" in choices or "MAIN" in choices:
            return
        ps.state_stack.pop()
        ps.value_stack.pop()


def _statement_end(text: str, pos: int) -> tuple[int, int]:
    """(where skipping stops, the offset of the token parsing resumes at) for a statement
    broken at char offset `pos`: after its `;`, or at a `}` that closes what is open, or
    at `main` or `map`, or after a whole `{ ... }` (the rest of a broken section or
    block). Comments and strings are skipped as the lexer skips them."""
    depth = 0
    i, n = pos, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
            continue
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            i = n if j < 0 else j + 2
            continue
        if c == '"':
            j = text.find('"', i + 1)
            k = text.find("\n", i + 1)
            i = n if j < 0 else (k if 0 <= k < j else j + 1)
            continue
        if c == "{":
            depth += 1
        elif c == "}":
            if depth == 0:
                return i, i
            depth -= 1
            if depth == 0:
                return i + 1, _next_token_pos(text, i + 1)
        elif c == ";" and depth == 0:
            return i + 1, _next_token_pos(text, i + 1)
        elif depth == 0 and _keyword_at(text, i):
            return i, i
        i += 1
    return n, n


def _keyword_at(text: str, i: int) -> bool:
    for word in ("main", "map"):
        if text.startswith(word, i) and (i == 0 or not _word_char(text[i - 1])) and (
                i + len(word) >= len(text) or not _word_char(text[i + len(word)])):
            return True
    return False


def _word_char(c: str) -> bool:
    return c.isalnum() or c in "_."


def _next_token_pos(text: str, i: int) -> int:
    """The offset of the next token at or after `i` (spaces and comments skipped)."""
    n = len(text)
    while i < n:
        if text[i].isspace():
            i += 1
        elif text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            i = n if j < 0 else j + 2
        else:
            return i
    return n


def _token_pos(token: Token, source: Source) -> int:
    return len(source.text) if token.type == "$END" else token.start_pos  # type: ignore[return-value]  # (1)


def _error_pos(exc: UnexpectedInput, source: Source) -> int:
    if isinstance(exc, UnexpectedToken):
        return _token_pos(exc.token, source)
    return exc.pos_in_stream  # type: ignore[return-value]  # (1)
