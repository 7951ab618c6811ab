"""Read decision lists from text, without ``eval``: a tokenizer and a recursive-descent parser.

Grammar (case-insensitive; spaces and newlines are free; ``;`` between branches
may be left out; ``else if`` is the same as ``elif``)::

    list       := "if" cond THEN phase ( ";"? ELIF cond THEN phase )*
                  ";"? "else" ","? ACTION? phase ";"? END
    THEN       := "then" ACTION? | "," ACTION  -- ACTION := "action" "=", as the paper writes it
    ELIF       := "elif" | "else" "if"
    cond       := conj ( "or" conj )*
    conj       := neg ( "and" neg )*
    neg        := "not" neg | "(" cond ")" | compare
    compare    := VAR OP LEVEL                 -- VAR: c1..cK or config1..configK
    OP         := "=" | "==" | "!=" | ">=" | "<=" | ">" | "<"
    LEVEL      := "L" | "M" | "H" | "low" | "medium" | "high"     (ordered L < M < H)
    phase      := 1 | 2 | ... | K

K is the signal's number of green phases (``n_phases``, 4 on the built-in grid).
So ``if c1=H then 1; elif c4=H then 4; else 2`` and the paper's
``If Config1 = H, action = 1 else if Config4 = H, action = 4 else action = 2``
mean the same list. Errors raise :class:`DecisionListSyntaxError`, whose message
names the offending token and its line and column and shows the line with a caret.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import NoReturn

from mairl.controllers.decision_list import And, Branch, Compare, Condition, DecisionList, Not, Or
from mairl.envs.traffic.state_codec import N_PHASES, n_states
from mairl.errors import ValidationError

_TOKEN = re.compile(
    r"(?P<space>\s+)|(?P<word>[A-Za-z_][A-Za-z_0-9]*)|(?P<number>[0-9]+)"
    r"|(?P<op>==|!=|>=|<=|=|>|<)|(?P<punct>[();,])"
)
_VARIABLE = re.compile(r"(?:c|config)([0-9]+)")
_LEVELS = {"l": 0, "low": 0, "m": 1, "medium": 1, "h": 2, "high": 2}
_KEYWORDS = {"if", "then", "elif", "else", "and", "or", "not", "action"}
# brackets and "not"s nested deeper than this are refused (a real list nests a few levels;
# the parser recurses once per level, and Python's stack is finite)
MAX_DEPTH = 100
SHOWN = 40  # characters of the source line shown on each side of an error


class DecisionListSyntaxError(ValidationError):
    """Malformed decision-list text; ``token``, ``line`` and ``column`` (1-based) locate it."""

    def __init__(self, message: str, *, text: str, token: str, line: int, column: int) -> None:
        source_line = text.split("\n")[line - 1]
        caret = column - 1
        if len(source_line) > 2 * SHOWN:  # a long line: the part around the column
            start = max(0, caret - SHOWN)
            source_line = source_line[start : caret + SHOWN]
            caret -= start
        short = token if len(token) <= SHOWN else token[:SHOWN] + "..."
        shown = "end of text" if token == "" else repr(short)
        super().__init__(
            f"{message} at {shown}, line {line}, column {column}:\n"
            f"    {source_line}\n    {' ' * caret}^"
        )
        self.reason = message
        self.text = text
        self.token = token
        self.line = line
        self.column = column


@dataclass(frozen=True)
class Token:
    kind: str  # "word", "number", "op", "punct" or "end"
    text: str  # as written (case kept, for messages)
    offset: int  # character offset into the whole text

    @property
    def value(self) -> str:
        return self.text.lower()


def tokenize(text: str) -> list[Token]:
    """Split ``text`` into tokens; the last one has kind ``"end"``."""
    tokens: list[Token] = []
    pos = 0
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if match is None:
            _fail(text, Token("char", text[pos], pos), "unexpected character")
        kind = match.lastgroup
        if kind != "space":
            tokens.append(Token(str(kind), match.group(), pos))
        pos = match.end()
    tokens.append(Token("end", "", len(text)))
    return tokens


def _fail(text: str, token: Token, message: str) -> NoReturn:
    line = text.count("\n", 0, token.offset) + 1
    line_start = text.rfind("\n", 0, token.offset) + 1
    raise DecisionListSyntaxError(
        message, text=text, token=token.text, line=line, column=token.offset - line_start + 1
    )


class _Parser:
    def __init__(self, text: str, n_phases: int = N_PHASES) -> None:
        self.text = text
        self.k = n_phases
        self.tokens = tokenize(text)
        self.pos = 0
        self.depth = 0

    @property
    def peek(self) -> Token:
        return self.tokens[self.pos]

    def next(self) -> Token:
        token = self.tokens[self.pos]
        if token.kind != "end":
            self.pos += 1
        return token

    def error(self, message: str, token: Token | None = None) -> NoReturn:
        _fail(self.text, self.peek if token is None else token, message)

    def accept(self, value: str) -> bool:
        if self.peek.kind != "end" and self.peek.value == value:
            self.pos += 1
            return True
        return False

    def expect(self, value: str, what: str | None = None) -> None:
        if not self.accept(value):
            self.error(f"expected {what or repr(value)}")

    # list := "if" cond THEN phase (ELIF cond THEN phase)* "else" phase END
    def decision_list(self) -> DecisionList:
        self.expect("if", "'if' at the start of the list")
        branches = [self.branch()]
        while True:
            self.accept(";")
            if self.accept("elif"):
                branches.append(self.branch())
            elif self.accept("else"):
                if self.accept("if"):
                    branches.append(self.branch())
                    continue
                self.accept(",")
                self.action_marker()
                default = self.phase()
                break
            else:
                self.error("expected 'elif' or 'else' (every list needs a final 'else PHASE')")
        self.accept(";")
        if self.peek.kind != "end":
            self.error("unexpected text after the final 'else' branch")
        return DecisionList(tuple(branches), default, self.k)

    def branch(self) -> Branch:
        condition = self.condition()
        if self.accept(","):
            if not self.action_marker():
                self.error("expected 'action =' after ','")
        else:
            self.expect("then", "'then' after the condition")
            self.action_marker()
        return Branch(condition, self.phase())

    def action_marker(self) -> bool:
        """Optional ``action =`` before a phase (the paper's wording)."""
        if not self.accept("action"):
            return False
        if self.peek.kind == "op" and self.peek.value in ("=", "=="):
            self.next()
            return True
        self.error("expected '=' after 'action'")

    def phase(self) -> int:
        token = self.peek
        if token.kind != "number":
            self.error(f"expected a phase number 1..{self.k}")
        value = int(token.text) if len(token.text) <= 6 else 0
        if not 1 <= value <= self.k:
            self.error(f"phase {token.text} is out of range 1..{self.k}")
        self.next()
        return value - 1

    # cond := conj ("or" conj)*
    def condition(self) -> Condition:
        terms = [self.conjunction()]
        while self.accept("or"):
            terms.append(self.conjunction())
        return _flatten(Or, terms)

    def conjunction(self) -> Condition:
        terms = [self.negation()]
        while self.accept("and"):
            terms.append(self.negation())
        return _flatten(And, terms)

    def negation(self) -> Condition:
        if self.peek.value in ("not", "(") and self.peek.kind != "end":
            if self.depth >= MAX_DEPTH:
                self.error(f"brackets and 'not' nested more than {MAX_DEPTH} deep")
            self.depth += 1
            try:
                if self.accept("not"):
                    return Not(self.negation())
                self.next()  # "("
                inner = self.condition()
                self.expect(")", "')' to close the bracket")
                return inner
            finally:
                self.depth -= 1
        return self.comparison()

    def comparison(self) -> Compare:
        var = self.peek
        match = _VARIABLE.fullmatch(var.value) if var.kind == "word" else None
        if match is None:
            what = "a keyword" if var.value in _KEYWORDS else "a token"
            self.error(
                f"expected a comparison such as 'c1=H' (variables c1..c{self.k} or "
                f"config1..config{self.k}), found {what}"
            )
        digits = match.group(1)
        phase = int(digits) if len(digits) <= 6 else 0
        if not 1 <= phase <= self.k:
            self.error(f"unknown variable: phases are numbered 1..{self.k}")
        self.next()
        op = self.peek
        if op.kind != "op":
            self.error("expected a comparison operator (=, !=, >=, <=, >, <)")
        self.next()
        level = self.peek
        if level.kind != "word" or level.value not in _LEVELS:
            self.error("expected a density level L, M or H")
        self.next()
        return Compare(phase - 1, "=" if op.value == "==" else op.value, _LEVELS[level.value])


def _flatten(kind: type[And] | type[Or], terms: list[Condition]) -> Condition:
    if len(terms) == 1:
        return terms[0]
    flat: list[Condition] = []
    for term in terms:
        flat.extend(term.operands if isinstance(term, kind) else (term,))
    return kind(tuple(flat))


def parse_decision_list(text: str, n_phases: int = N_PHASES) -> DecisionList:
    """Parse decision-list ``text`` (grammar in the module docstring) into a :class:`DecisionList`
    for a signal with ``n_phases`` green phases.

    Raises :class:`DecisionListSyntaxError` (a ``ValidationError``) that points at the bad token.
    """
    if not isinstance(text, str):
        raise TypeError(f"decision-list text must be a str; got {type(text).__name__}")
    n_states(n_phases)  # validates K
    return _Parser(text, n_phases).decision_list()


def parse_condition(text: str, n_phases: int = N_PHASES) -> Condition:
    """Parse a bare condition such as ``c1>=M and not c2=H``."""
    if not isinstance(text, str):
        raise TypeError(f"condition text must be a str; got {type(text).__name__}")
    parser = _Parser(text, n_phases)
    condition = parser.condition()
    if parser.peek.kind != "end":
        parser.error("unexpected text after the condition")
    return condition
