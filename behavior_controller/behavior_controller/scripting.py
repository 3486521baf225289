"""BehaviorTree.CPP v4's scripting language, ROS-free: a tokenizer, a precedence-climbing parser and an
evaluator. A script is parsed once (at mission load) into a Python closure; running it reads and writes a
blackboard. Used by Script, ScriptCondition, Precondition and the pre/post-condition attributes.

Supported: statements separated by ``;`` (or newlines); literals (integers, hex ``0x1F``, reals with an
exponent, ``'strings'``, ``true`` / ``false``); variables (blackboard keys, ``@key`` for the root
blackboard, registered enums); ``:=`` (create or assign), ``=`` (assign an existing entry), ``+= -= *= /=``;
``+ - * /``, ``..`` (string concatenation; ``+`` joins two strings too), ``& | ^ ~``, ``== != < > <= >=``
(chained like BT.CPP: ``a < b < c``), ``&& || !`` (``&&`` binds tighter), ``cond ? a : b``, parentheses.
Numbers compare with a
tolerance; a string compared with a number is read as a number (``'true'`` / ``'false'`` as 1 / 0)."""
from __future__ import annotations

import re
from typing import Any, Callable, Optional

Env = Any                     # a Blackboard-like object: get(key, default), has(key), set(key, value)
Script = Callable[[Env], Any]
_MISSING = object()
EPSILON = 1e-9


class ScriptError(ValueError):
    """A script that cannot be parsed, or fails when run (a missing variable, a type mismatch)."""


# ---------------------------------------------------------------------- tokens
_TOKEN = re.compile(r"""
    (?P<ws>[ \t\r\n]+)
  | (?P<number>0[xX][0-9a-fA-F]+(?![\w.])|(?:\d+\.\d+(?:[eE][-+]?\d+)?|\d+[eE][-+]?\d+|\d+)(?![\w.]))
  | (?P<string>'[^']*'|"[^"]*")
  | (?P<name>@?[A-Za-z_][A-Za-z0-9_]*)
  | (?P<op>:=|\+=|-=|\*=|/=|==|!=|<=|>=|&&|\|\||\.\.|[-+*/&|^~!<>=?:;()])
""", re.VERBOSE)


def tokenize(text: str) -> list[tuple[str, Any, int]]:
    """(kind, value, column) triples; kinds: number, string, name, op, end."""
    tokens, pos = [], 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise ScriptError(f"unexpected {text[pos:pos + 10]!r} at column {pos + 1} in script {text!r}")
        kind = m.lastgroup
        value = m.group(kind)
        if kind == "number":
            if value[:2].lower() == "0x":
                tokens.append(("number", int(value, 16), pos))
            elif re.fullmatch(r"\d+", value):
                tokens.append(("number", int(value), pos))
            else:
                tokens.append(("number", float(value), pos))
        elif kind == "string":
            tokens.append(("string", value[1:-1], pos))
        elif kind == "name":
            if value in ("true", "false"):
                tokens.append(("number", value == "true", pos))
            else:
                tokens.append(("name", value, pos))
        elif kind == "op":
            tokens.append(("op", value, pos))
        pos = m.end()
    tokens.append(("end", None, len(text)))
    return tokens


# ---------------------------------------------------------------------- values
def is_number(v: Any) -> bool:
    return isinstance(v, (int, float))        # bool is an int


def to_number(v: Any, what: str = "value") -> float:
    if is_number(v):
        return v
    if isinstance(v, str):
        text = v.strip()
        if text.lower() in ("true", "false"):
            return text.lower() == "true"
        try:
            return int(text, 0) if re.fullmatch(r"[-+]?(0[xX][0-9a-fA-F]+|\d+)", text) else float(text)
        except ValueError:
            pass
    raise ScriptError(f"{what} {v!r} is not a number")


def to_bool(v: Any) -> bool:
    if isinstance(v, str):
        text = v.strip().lower()
        if text in ("true", "1"):
            return True
        if text in ("false", "0", ""):
            return False
        raise ScriptError(f"{v!r} is not a boolean")
    if v is None:
        raise ScriptError("a variable that is not initialised is not a boolean")
    return bool(v)


def _same(a: float, b: float) -> bool:
    if isinstance(a, float) or isinstance(b, float):
        return abs(a - b) <= EPSILON * max(1.0, abs(a), abs(b))
    return a == b


def _compare(op: str, a: Any, b: Any) -> bool:
    if a is None or b is None:
        raise ScriptError(f"comparison '{op}' with a variable that is not initialised")
    if isinstance(a, str) and isinstance(b, str):
        x, y = a, b
        same = x == y
    else:
        x, y = to_number(a, "left operand"), to_number(b, "right operand")
        same = _same(x, y)
    if op == "==":
        return same
    if op == "!=":
        return not same
    if op == "<":
        return x < y and not same
    if op == ">":
        return x > y and not same
    if op == "<=":
        return x < y or same
    return x > y or same                      # >=


def _arith(op: str, a: Any, b: Any) -> Any:
    if a is None or b is None:
        raise ScriptError(f"operator '{op}' with a variable that is not initialised")
    if op == "..":
        return _text(a) + _text(b)
    if isinstance(a, str) or isinstance(b, str):
        if op == "+" and isinstance(a, str) and isinstance(b, str):
            return a + b
        raise ScriptError(f"operator '{op}' is not defined for strings ({a!r}, {b!r})")
    if op in "&|^":
        if not (_integral(a) and _integral(b)):
            raise ScriptError(f"bitwise '{op}' needs integers, got {a!r} and {b!r}")
        a, b = int(a), int(b)
        return a & b if op == "&" else a | b if op == "|" else a ^ b
    a, b = _plain(a), _plain(b)
    if op == "+":
        return a + b
    if op == "-":
        return a - b
    if op == "*":
        return a * b
    if b == 0:
        raise ScriptError("division by zero")
    result = a / b
    return int(result) if isinstance(a, int) and isinstance(b, int) and result == int(result) else result


def _plain(v: Any) -> Any:
    return int(v) if isinstance(v, bool) else v


def _integral(v: Any) -> bool:
    return isinstance(v, int) or (isinstance(v, float) and v == int(v))


def _text(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    return str(v)


def _assign_value(key: str, old: Any, new: Any) -> Any:
    """BT.CPP's type rule: an entry keeps its type once it has a value (a string may be read as a number)."""
    if old is _MISSING or old is None:
        return new
    if is_number(old):
        if is_number(new):
            return new
        if isinstance(new, str):
            try:
                return to_number(new)
            except ScriptError:
                raise ScriptError(f"cannot assign the string {new!r} to '{key}', a number") from None
        raise ScriptError(f"cannot assign {new!r} to '{key}', a number")
    if isinstance(old, str):
        if isinstance(new, str):
            return new
        raise ScriptError(f"cannot assign {new!r} to '{key}', a string")
    if type(old) is type(new):
        return new
    raise ScriptError(f"cannot assign {new!r} to '{key}' of type {type(old).__name__}")


# ---------------------------------------------------------------------- parser
_COMPARISONS = ("==", "!=", "<", ">", "<=", ">=")
_ASSIGNMENTS = (":=", "=", "+=", "-=", "*=", "/=")


class _Parser:
    def __init__(self, text: str, enums: dict[str, int]):
        self.text = text
        self.tokens = tokenize(text)
        self.i = 0
        self.enums = enums

    def peek(self) -> tuple[str, Any, int]:
        return self.tokens[self.i]

    def take(self) -> tuple[str, Any, int]:
        tok = self.tokens[self.i]
        self.i += 1
        return tok

    def accept(self, op: str) -> bool:
        kind, value, _ = self.peek()
        if kind == "op" and value == op:
            self.i += 1
            return True
        return False

    def fail(self, message: str) -> ScriptError:
        _, value, col = self.peek()
        found = "the end" if value is None else repr(value)
        return ScriptError(f"{message} at column {col + 1} (found {found}) in script {self.text!r}")

    def program(self) -> Script:
        statements = []
        while True:
            while self.accept(";"):
                pass
            if self.peek()[0] == "end":
                break
            statements.append(self.assignment())
            kind, value, _ = self.peek()
            if kind != "end" and not (kind == "op" and value == ";"):
                raise self.fail("expected ';' or the end of the script")
        if not statements:
            raise ScriptError(f"empty script {self.text!r}")
        if len(statements) == 1:
            return statements[0]

        def run(env, statements=tuple(statements)):
            result = None
            for statement in statements:
                result = statement(env)
            return result
        return run

    def assignment(self) -> Script:
        kind, value, _ = self.peek()
        nxt = self.tokens[self.i + 1]
        if kind == "name" and nxt[0] == "op" and nxt[1] in _ASSIGNMENTS:
            self.i += 2
            return _assign(value, nxt[1], self.assignment())
        start = self.i
        expr = self.ternary()
        kind, value, _ = self.peek()
        if kind == "op" and value in _ASSIGNMENTS:
            self.i = start
            raise self.fail("the left side of an assignment must be a variable")
        return expr

    def ternary(self) -> Script:
        cond = self.logical()
        if self.accept("?"):
            yes = self.ternary()
            if not self.accept(":"):
                raise self.fail("expected ':' of 'cond ? a : b'")
            no = self.ternary()
            return lambda env: yes(env) if to_bool(cond(env)) else no(env)
        return cond

    def logical(self) -> Script:
        left = self.logical_and()
        while self.accept("||"):
            right = self.logical_and()
            left = (lambda a, b: lambda env: to_bool(a(env)) or to_bool(b(env)))(left, right)
        return left

    def logical_and(self) -> Script:
        left = self.comparison()
        while self.accept("&&"):
            right = self.comparison()
            left = (lambda a, b: lambda env: to_bool(a(env)) and to_bool(b(env)))(left, right)
        return left

    def comparison(self) -> Script:
        first = self.bit_or()
        ops, operands = [], [first]
        while self.peek()[0] == "op" and self.peek()[1] in _COMPARISONS:
            ops.append(self.take()[1])
            operands.append(self.bit_or())
        if not ops:
            return first

        def run(env, ops=tuple(ops), operands=tuple(operands)):
            left = operands[0](env)
            for op, operand in zip(ops, operands[1:]):
                right = operand(env)
                if not _compare(op, left, right):
                    return False
                left = right
            return True
        return run

    def _binary(self, ops: tuple[str, ...], operand: Callable[[], Script]) -> Script:
        left = operand()
        while self.peek()[0] == "op" and self.peek()[1] in ops:
            op = self.take()[1]
            right = operand()
            left = (lambda o, a, b: lambda env: _arith(o, a(env), b(env)))(op, left, right)
        return left

    def bit_or(self) -> Script:
        return self._binary(("|", "^"), self.bit_and)

    def bit_and(self) -> Script:
        return self._binary(("&",), self.sum)

    def sum(self) -> Script:
        return self._binary(("+", "-", ".."), self.product)

    def product(self) -> Script:
        return self._binary(("*", "/"), self.prefix)

    def prefix(self) -> Script:
        if self.accept("-"):
            inner = self.prefix()
            return lambda env: -_plain(to_number(_initialised(inner(env), "-"), "operand of '-'"))
        if self.accept("!"):
            inner = self.prefix()
            return lambda env: not to_bool(inner(env))
        if self.accept("~"):
            inner = self.prefix()
            return lambda env: ~int(to_number(_initialised(inner(env), "~")))
        return self.atom()

    def atom(self) -> Script:
        kind, value, _ = self.peek()
        if kind in ("number", "string"):
            self.i += 1
            return lambda env, v=value: v
        if kind == "name":
            self.i += 1
            if value in self.enums:
                return lambda env, v=self.enums[value]: v
            return _variable(value)
        if self.accept("("):
            inner = self.assignment()
            if not self.accept(")"):
                raise self.fail("expected ')'")
            return inner
        raise self.fail("expected a value, a variable or '('")


def _initialised(v: Any, op: str) -> Any:
    if v is None:
        raise ScriptError(f"operator '{op}' with a variable that is not initialised")
    return v


def _variable(name: str) -> Script:
    def run(env):
        value = env.get(name, _MISSING)
        if value is _MISSING:
            raise ScriptError(f"variable '{name}' is not on the blackboard")
        return value
    return run


def _assign(name: str, op: str, rhs: Script) -> Script:
    def run(env):
        old = env.get(name, _MISSING)
        if old is _MISSING and op != ":=":
            raise ScriptError(f"'{name}' does not exist; use ':=' to create it")
        value = rhs(env)
        if value is None:
            raise ScriptError(f"the right side of '{name} {op}' is not initialised")
        if op in (":=", "="):
            new = _assign_value(name, old, value)
        else:
            if old is None:
                raise ScriptError(f"'{name}' is not initialised")
            new = _arith(op[0], old, value)
            if isinstance(old, int) and not isinstance(old, bool) and isinstance(new, float) and new == int(new):
                new = int(new)
        env.set(name, new)
        return new
    return run


def parse(text: str, enums: Optional[dict[str, int]] = None) -> Script:
    """Compile a script once; the result runs it on a blackboard and returns the last statement's value."""
    if not isinstance(text, str):
        raise ScriptError(f"a script must be text, got {text!r}")
    return _Parser(text, dict(enums or {})).program()


def parse_literal(text: str) -> Any:
    """One literal (what BT.CPP's AnyValue rule accepts): a number, a quoted string, true or false."""
    tokens = tokenize(text.strip())
    if len(tokens) == 2 and tokens[0][0] in ("number", "string"):
        return tokens[0][1]
    if len(tokens) == 3 and tokens[0] == ("op", "-", 0) and tokens[1][0] == "number":
        return -tokens[1][1]
    raise ScriptError(f"{text!r} is not a literal")


def evaluate(text: str, env: Env, enums: Optional[dict[str, int]] = None) -> Any:
    """Parse and run (tests and tools; nodes parse once at load)."""
    return parse(text, enums)(env)


def truthy(value: Any) -> bool:
    """A script's result as a condition."""
    return to_bool(value)


__all__ = ["ScriptError", "parse", "parse_literal", "evaluate", "truthy", "tokenize"]
