"""Exact expressions for scheme files: a bounded, eval-free parser and an evaluator over Q and Q(zeta_N)."""

from __future__ import annotations

import math
import re
from collections.abc import Collection, Iterator, Mapping
from dataclasses import dataclass, field
from typing import NamedTuple

from flint import fmpq

from rigsub.exact.cyclotomic import Cyclo, CyclotomicField, Exact, embed, field_order, in_field, simplify
from rigsub.kernel.errors import RigsubError

MAX_LENGTH = 10**6
"""Characters in an expression, not counting whitespace."""
MAX_DEPTH = 50
"""Nesting of parentheses, function calls, signs and exponents."""
MAX_DIGITS = 1000
"""Significant digits of a number literal."""
MAX_DECIMAL_EXPONENT = 100
"""|e| of a number literal m * 10^e (m without trailing zeros)."""
MAX_EXPONENT = 10_000
"""|k| of a power x**k."""
MAX_POWER_BITS = 100_000
"""Estimated size (bits) of one coefficient of any value an evaluation computes: a power, a product, a sum."""
MAX_VALUE_SIZE = 2**24
"""Estimated size (bits) of the whole representation of any value an evaluation computes (its coefficients in
Q(zeta_N) times their bits): bounded before each product, power or change of field, so that no chain of parameters
(p0 = p1*p1, p1 = p2*p2, ...) or power of a dense element of a large field grows without bound."""
MAX_INVERSE_WORK = 2**26
"""Estimated work of an exact inverse in Q(zeta_N) (an extended gcd with the N-th cyclotomic polynomial), counted as
phi(N)^2 times the element's coefficient bits: 1/(2 + cos(2 pi/n)) costs 2.0e7 at n = 2003 (0.6 s) and 6.7e7 at
n = 8192 (4 s); in Q(zeta_99991) it would cost 2e11 (hours)."""
MAX_FIELD_ORDER = 100_000
"""N of the largest cyclotomic field Q(zeta_N) an evaluation may enter."""

FUNCTIONS = ("cos", "sin")
RESERVED = frozenset({"n", "j", "pi", "sqrt", *FUNCTIONS})
"""Names that cannot name a parameter."""

_WHITESPACE = " \t\r\n"
_TOKEN = re.compile(
    r"(?P<number>(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)|(?P<op>\*\*|[-+*/()])"
)
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


class ExpressionError(RigsubError):
    """An expression that cannot be parsed or evaluated: key path, what is wrong, 1-based column, what is accepted."""


@dataclass(frozen=True)
class Number:
    """A literal: an integer or a finite decimal, exactly."""

    value: fmpq
    column: int = field(compare=False)


@dataclass(frozen=True)
class Name:
    """n, j, pi or a parameter."""

    name: str
    column: int = field(compare=False)


@dataclass(frozen=True)
class Call:
    """cos(argument) or sin(argument)."""

    function: str
    argument: Node
    column: int = field(compare=False)


@dataclass(frozen=True)
class Unary:
    """+operand or -operand."""

    sign: str
    operand: Node
    column: int = field(compare=False)


@dataclass(frozen=True)
class Power:
    """base**exponent; the exponent must evaluate to an integer."""

    base: Node
    exponent: Node
    column: int = field(compare=False)


@dataclass(frozen=True)
class Operation:
    """One 'operator operand' link of a sum or a product; column is the operator's."""

    operator: str
    operand: Node
    column: int = field(compare=False)


@dataclass(frozen=True)
class Sum:
    """first (+|-) operand (+|-) operand ..., evaluated left to right (a parenthesised sum as a later operand stays
    nested)."""

    first: Node
    rest: tuple[Operation, ...]


@dataclass(frozen=True)
class Product:
    """first (*|/) operand (*|/) operand ..."""

    first: Node
    rest: tuple[Operation, ...]


Node = Number | Name | Call | Unary | Power | Sum | Product


# ---------------------------------------------------------------------------------------------------- parsing


class _Token(NamedTuple):
    kind: str  # "number" | "name" | "op" | "end"
    text: str
    column: int


def _tokens(text: str, key: str) -> list[_Token]:
    tokens: list[_Token] = []
    pos = 0
    while True:
        while pos < len(text) and text[pos] in _WHITESPACE:
            pos += 1
        if pos == len(text):
            tokens.append(_Token("end", "", pos + 1))
            return tokens
        match = _TOKEN.match(text, pos)
        if match is None:
            char = text[pos]
            hint = "powers are written **" if char == "^" else "accepted: numbers, names, + - * / ** ( )"
            raise ExpressionError(f"{key}: unexpected character {char!r} at column {pos + 1} ({hint})")
        kind = match.lastgroup
        assert kind is not None
        tokens.append(_Token(kind, match.group(), pos + 1))
        pos = match.end()


def _literal(token: _Token, key: str) -> fmpq:
    """The exact value of a number literal, its size bounded before any large integer is formed."""
    mantissa, _, exponent = token.text.lower().partition("e")
    whole, _, fraction = mantissa.partition(".")
    digits = (whole + fraction).lstrip("0")
    significant = digits.rstrip("0")
    scale = int(exponent or "0") - len(fraction) + (len(digits) - len(significant))
    if len(significant) > MAX_DIGITS:
        raise ExpressionError(
            f"{key}: the number at column {token.column} has {len(significant)} significant digits "
            f"(at most {MAX_DIGITS} are accepted)"
        )
    if not significant:
        return fmpq(0)
    if abs(scale) > MAX_DECIMAL_EXPONENT:
        raise ExpressionError(
            f"{key}: the number at column {token.column} has decimal exponent {scale} "
            f"(at most {MAX_DECIMAL_EXPONENT} in magnitude is accepted)"
        )
    m = int(significant)
    return fmpq(m * 10**scale) if scale >= 0 else fmpq(m, 10**-scale)


class _Parser:
    """Recursive descent over expr := term (('+'|'-') term)*, term := unary (('*'|'/') unary)*,
    unary := ('+'|'-') unary | power, power := primary ('**' unary)?, primary := number | name | name '(' expr ')'
    | '(' expr ')'. Depth is counted, so the recursion is bounded by MAX_DEPTH, never by Python's stack."""

    def __init__(self, text: str, key: str, parameters: Collection[str], allow_j: bool) -> None:
        self.key = key
        self.parameters = parameters
        self.allow_j = allow_j
        self.tokens = _tokens(text, key)
        self.position = 0
        self.depth = 0
        self.trig = 0

    def fail(self, message: str) -> ExpressionError:
        return ExpressionError(f"{self.key}: {message}")

    def peek(self) -> _Token:
        return self.tokens[self.position]

    def advance(self) -> _Token:
        token = self.tokens[self.position]
        self.position += 1
        return token

    def enter(self, column: int) -> None:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise self.fail(f"nesting deeper than {MAX_DEPTH} levels at column {column}")

    def whole(self) -> Node:
        node = self.expr()
        self.close(None)
        return node

    def close(self, opening: _Token | None) -> None:
        """The token after a complete expression: the end (top level) or the ')' matching ``opening``."""
        token = self.advance()
        if (token.kind == "end") if opening is None else (token.text == ")"):
            return
        if token.text == ")":
            raise self.fail(f"unmatched ')' at column {token.column}")
        if token.kind == "end":
            assert opening is not None
            raise self.fail(f"unclosed '(' at column {opening.column}")
        raise self.fail(
            f"missing operator before {token.text!r} at column {token.column} (products are written with *)"
        )

    def expr(self) -> Node:
        first = self.term()
        rest: list[Operation] = []
        while self.peek().text in ("+", "-"):
            op = self.advance()
            rest.append(Operation(op.text, self.term(), op.column))
        if isinstance(first, Sum) and rest:  # (a - b) - c is a - b - c: the same left-to-right evaluation
            return Sum(first.first, first.rest + tuple(rest))
        return Sum(first, tuple(rest)) if rest else first

    def term(self) -> Node:
        first = self.unary()
        rest: list[Operation] = []
        while self.peek().text in ("*", "/"):
            op = self.advance()
            rest.append(Operation(op.text, self.unary(), op.column))
        if isinstance(first, Product) and rest:
            return Product(first.first, first.rest + tuple(rest))
        return Product(first, tuple(rest)) if rest else first

    def unary(self) -> Node:
        if self.peek().text not in ("+", "-"):
            return self.power()
        sign = self.advance()
        self.enter(sign.column)
        operand = self.unary()
        self.depth -= 1
        return Unary(sign.text, operand, sign.column)

    def power(self) -> Node:
        base = self.primary()
        if self.peek().text != "**":
            return base
        op = self.advance()
        self.enter(op.column)
        exponent = self.unary()
        self.depth -= 1
        return Power(base, exponent, op.column)

    def primary(self) -> Node:
        previous = self.tokens[self.position - 1] if self.position else None
        token = self.advance()
        if token.kind == "number":
            return Number(_literal(token, self.key), token.column)
        if token.kind == "name":
            return self.name(token)
        if token.text == "(":
            self.enter(token.column)
            node = self.expr()
            self.close(token)
            self.depth -= 1
            return node
        if token.kind == "end" or token.text == ")":
            if previous is None:
                raise self.fail(f"unmatched ')' at column {token.column}")
            if previous.text == "(":
                if token.kind == "end":
                    raise self.fail(f"unclosed '(' at column {previous.column}")
                raise self.fail(f"empty parentheses at column {previous.column}")
            raise self.fail(f"dangling operator {previous.text!r} at column {previous.column}")
        raise self.fail(f"unexpected {token.text!r} at column {token.column} (expected a number, a name or '(')")

    def name(self, token: _Token) -> Node:
        name, column = token.text, token.column
        called = self.peek().text == "("
        if name == "sqrt":
            raise self.fail(
                f"sqrt at column {column} is not supported: a square root is not exact in a cyclotomic field "
                "(accepted functions: cos, sin of rational multiples of pi)"
            )
        if called:
            if name not in FUNCTIONS:
                raise self.fail(f"unknown function {name!r} at column {column} (accepted functions: cos, sin)")
            opening = self.advance()
            self.enter(opening.column)
            self.trig += 1
            argument = self.expr()
            self.close(opening)
            self.trig -= 1
            self.depth -= 1
            return Call(name, argument, column)
        if name in FUNCTIONS:
            raise self.fail(f"{name} at column {column} must be called as {name}(...)")
        if name == "pi" and not self.trig:
            raise self.fail(f"pi at column {column} is accepted only inside cos(...) and sin(...)")
        if name == "j" and not self.allow_j:
            raise self.fail(
                f"the neighbour index j at column {column} is not accepted here (only in per-neighbour weights)"
            )
        if name in ("n", "j", "pi") or name in self.parameters:
            return Name(name, column)
        raise self.fail(f"unknown name {name!r} at column {column} ({self.accepted()})")

    def accepted(self) -> str:
        names = ", ".join(["n", *(["j"] if self.allow_j else []), "pi", *FUNCTIONS])
        if not self.parameters:
            return f"accepted: {names}"
        plural = "s" if len(self.parameters) > 1 else ""
        return f"accepted: {names} and the parameter{plural} {', '.join(sorted(self.parameters))}"


# ---------------------------------------------------------------------------------------------------- evaluation

Angle = tuple[Exact, Exact]
"""a + b*pi: the values inside cos/sin arguments (b = 0 everywhere else)."""

_ZERO = fmpq(0)


def _is_zero(x: Exact) -> bool:
    return x.is_zero() if isinstance(x, Cyclo) else bool(x == 0)


def _bits(x: Exact) -> int:
    if isinstance(x, Cyclo):
        return int(x.poly.numer().height_bits()) + int(x.poly.denom().bit_length()) + x.field.degree.bit_length()
    return max(int(x.p.bit_length()), int(x.q.bit_length()))


def _terms(x: Exact) -> int:
    """How many coefficients represent x (1 for a rational)."""
    return max(int(x.poly.degree()) + 1, 1) if isinstance(x, Cyclo) else 1


def _degree(x: Exact, y: Exact) -> int:
    """The degree phi(N) of the field a product of x and y lies in (1 when both are rational)."""
    return max((v.field.degree for v in (x, y) if isinstance(v, Cyclo)), default=1)


def _product_shape(x: Exact, y: Exact) -> tuple[int, int]:
    """An upper estimate of (coefficient bits, coefficients) of x * y, before it is computed: the bits add, plus the
    logarithm of the number of products summed into one coefficient."""
    tx, ty = _terms(x), _terms(y)
    terms = min(_degree(x, y), tx + ty - 1)
    return _bits(x) + _bits(y) + (min(tx, ty) - 1).bit_length(), terms


def _power_shape(x: Exact, exponent: int) -> tuple[int, int]:
    """An upper estimate of (coefficient bits, coefficients) of x**exponent (exponent >= 1), before it is computed."""
    tx = _terms(x)
    degree = x.field.degree if isinstance(x, Cyclo) else 1
    return exponent * (_bits(x) + (tx - 1).bit_length()), min(degree, exponent * (tx - 1) + 1)


def _cos_turns(turns: fmpq) -> tuple[int, Exact | None]:
    """cos(2 pi turns) = (zeta_q^p + zeta_q^-p)/2 for turns = p/q, in the least cyclotomic field that holds it.

    Q(zeta_q) = Q(zeta_(q/2)) for q = 2 (mod 4), where zeta_q = -zeta_(q/2)^((q/2 + 1)/2); so the field order
    (returned first; the value is None when it exceeds MAX_FIELD_ORDER) is never 2 mod 4.
    """
    q = int(turns.q)
    p = int(turns.p) % q
    order = q // 2 if q % 4 == 2 else q
    if order > MAX_FIELD_ORDER:
        return order, None
    if order == q:
        return order, simplify(CyclotomicField.of(order).cos2pi(p))
    exponent = p * (order + 1) // 2
    value = CyclotomicField.of(order).cos2pi(exponent)
    return order, simplify(-value if p % 2 else value)


def _point(n: int, j: int | None) -> str:
    return f"n = {n}" if j is None else f"n = {n}, j = {j}"


class _Evaluation:
    """One evaluation of an expression tree at (n, j, parameter values); every value exact."""

    def __init__(self, key: str, n: int, j: int | None, parameters: Mapping[str, Exact]) -> None:
        self.key, self.n, self.j, self.parameters = key, n, j, parameters

    def fail(self, message: str) -> ExpressionError:
        return ExpressionError(f"{self.key} ({_point(self.n, self.j)}): {message}")

    def common(self, x: Exact, y: Exact, column: int) -> tuple[Exact, Exact]:
        """x and y in their least common field Q(zeta_lcm)."""
        if not (isinstance(x, Cyclo) and isinstance(y, Cyclo)) or x.field.order == y.field.order:
            return x, y
        order = math.lcm(x.field.order, y.field.order)
        if order > MAX_FIELD_ORDER:
            raise self.fail(
                f"the operation at column {column} needs Q(zeta_{order}) (at most Q(zeta_{MAX_FIELD_ORDER}) "
                "is accepted)"
            )
        degree = CyclotomicField.of(order).degree
        for value in (x, y):
            self.bounded(f"the operation at column {column}", (_bits(value), degree))
        return embed(x, order), embed(y, order)

    def add(self, x: Exact, y: Exact, column: int) -> Exact:
        if _is_zero(y):
            return x
        if _is_zero(x):
            return y
        x, y = self.common(x, y, column)
        return simplify(x + y)

    def bounded(self, what: str, shape: tuple[int, int]) -> None:
        """ExpressionError unless a value of this estimated (coefficient bits, coefficients) is affordable."""
        bits, terms = shape
        if bits > MAX_POWER_BITS:
            raise self.fail(f"{what} would have about {bits} bits (at most {MAX_POWER_BITS} are accepted)")
        if bits * terms > MAX_VALUE_SIZE:
            raise self.fail(
                f"{what} would have about {terms} coefficients of {bits} bits (at most {MAX_VALUE_SIZE} bits in all "
                "are accepted)"
            )

    def mul(self, x: Exact, y: Exact, column: int) -> Exact:
        if _is_zero(x) or _is_zero(y):
            return _ZERO
        x, y = self.common(x, y, column)
        self.bounded(f"the product at column {column}", _product_shape(x, y))
        return simplify(x * y)

    def inverse(self, c: Exact, column: int) -> Exact:
        """1/c exactly, its cost bounded first (MAX_INVERSE_WORK)."""
        if isinstance(c, Cyclo):
            work = c.field.degree**2 * _bits(c)
            if work > MAX_INVERSE_WORK:
                raise self.fail(
                    f"the division at column {column} inverts an element of Q(zeta_{c.field.order}) at a cost of about "
                    f"{work:.1e} (at most {MAX_INVERSE_WORK:.1e} is accepted)"
                )
        return simplify(1 / c)

    def value(self, node: Node) -> Exact:
        """The value of a tree; its pi part is 0, since the parser admits pi only inside cos and sin."""
        a, _ = self.angle(node)
        return a

    def angle(self, node: Node) -> Angle:
        if isinstance(node, Number):
            return node.value, _ZERO
        if isinstance(node, Name):
            return self.name(node)
        if isinstance(node, Call):
            return self.call(node), _ZERO
        if isinstance(node, Unary):
            a, b = self.angle(node.operand)
            return (a, b) if node.sign == "+" else (-a, -b)
        if isinstance(node, Power):
            return self.power(node)
        total = self.angle(node.first)
        for link in node.rest:
            operand = self.angle(link.operand)
            if link.operator in "+-":
                if link.operator == "-":
                    operand = (-operand[0], -operand[1])
                total = (self.add(total[0], operand[0], link.column), self.add(total[1], operand[1], link.column))
            else:
                total = self.multiply(total, operand, link)
        return total

    def name(self, node: Name) -> Angle:
        if node.name == "pi":
            return _ZERO, fmpq(1)
        if node.name == "n":
            return fmpq(self.n), _ZERO
        if node.name == "j":
            if self.j is None:
                raise self.fail(f"j at column {node.column} needs a neighbour index, and none was given")
            return fmpq(self.j), _ZERO
        if node.name not in self.parameters:
            raise self.fail(f"no value for the parameter {node.name!r} at column {node.column}")
        return self.parameters[node.name], _ZERO

    def multiply(self, x: Angle, y: Angle, link: Operation) -> Angle:
        (a, b), (c, d) = x, y
        if link.operator == "*":
            if not (_is_zero(b) or _is_zero(d)):
                raise self.fail(f"pi times pi at column {link.column} is not a rational multiple of pi")
            pi_part = self.add(self.mul(a, d, link.column), self.mul(b, c, link.column), link.column)
            return self.mul(a, c, link.column), pi_part
        if not _is_zero(d):
            raise self.fail(f"division by a multiple of pi at column {link.column} (pi may only multiply)")
        if _is_zero(c):
            raise self.fail(f"division by zero at column {link.column}")
        inverse = self.inverse(c, link.column)
        return self.mul(a, inverse, link.column), self.mul(b, inverse, link.column)

    def power(self, node: Power) -> Angle:
        (a, b), (k, pi_part) = self.angle(node.base), self.angle(node.exponent)
        at = f"at column {node.column}"
        if not _is_zero(pi_part) or isinstance(k, Cyclo) or k.q != 1:
            shown = "a multiple of pi" if not _is_zero(pi_part) else ("irrational" if isinstance(k, Cyclo) else k)
            raise self.fail(f"the exponent {at} is not an integer (it is {shown})")
        exponent = int(k.p)
        if not _is_zero(b):
            if exponent in (0, 1):
                return (fmpq(1), _ZERO) if exponent == 0 else (a, b)
            raise self.fail(f"a power of pi {at} is not a rational multiple of pi")
        if abs(exponent) > MAX_EXPONENT:
            raise self.fail(f"the exponent {exponent} {at} is too large (at most {MAX_EXPONENT} in magnitude)")
        if _is_zero(a):
            if exponent < 0:
                raise self.fail(f"negative power of zero {at}")
            return (fmpq(1) if exponent == 0 else _ZERO), _ZERO
        if exponent < 0:
            a, exponent = self.inverse(a, node.column), -exponent
        if exponent == 0:
            return fmpq(1), _ZERO
        self.bounded(f"the power {at}", _power_shape(a, exponent))
        return simplify(a**exponent), _ZERO

    def call(self, node: Call) -> Exact:
        a, b = self.angle(node.argument)
        problem = f"the argument of {node.function} at column {node.column} is not a rational multiple of pi"
        if not _is_zero(a):
            raise self.fail(f"{problem} (it has a term without pi)")
        if isinstance(b, Cyclo):
            raise self.fail(f"{problem} (the multiple of pi is irrational)")
        turns = b / 2 if node.function == "cos" else b / 2 - fmpq(1, 4)  # sin x = cos(x - pi/2)
        order, value = _cos_turns(turns)
        if value is None:
            raise self.fail(
                f"{node.function} at column {node.column} needs Q(zeta_{order}) "
                f"(at most Q(zeta_{MAX_FIELD_ORDER}) is accepted)"
            )
        return value


# ---------------------------------------------------------------------------------------------------- canonical text

_LEVEL = {Sum: 1, Product: 2, Unary: 3, Power: 4}


def _wrapped(node: Node, level: int) -> str:
    text = _text(node)
    return f"({text})" if _LEVEL.get(type(node), 5) < level else text


def _text(node: Node) -> str:
    if isinstance(node, Number):
        return _number_text(node.value)
    if isinstance(node, Name):
        return node.name
    if isinstance(node, Call):
        return f"{node.function}({_text(node.argument)})"
    if isinstance(node, Unary):
        return node.sign + _wrapped(node.operand, 3)
    if isinstance(node, Power):
        return f"{_wrapped(node.base, 5)}**{_wrapped(node.exponent, 3)}"
    if isinstance(node, Sum):
        return _wrapped(node.first, 2) + "".join(f" {o.operator} {_wrapped(o.operand, 2)}" for o in node.rest)
    return _wrapped(node.first, 3) + "".join(f"{o.operator}{_wrapped(o.operand, 3)}" for o in node.rest)


def _number_text(value: fmpq) -> str:
    """The plain decimal, or m e k when that is shorter than a long plain form (a literal's value is m * 10^k)."""
    places = 0
    while 10**places % int(value.q):
        places += 1
    digits = str(int(value.p) * 10**places // int(value.q))
    plain = digits if not places else f"{digits[:-places] or '0'}.{digits[-places:].rjust(places, '0')}"
    significant = digits.rstrip("0") or "0"
    scientific = f"{significant}e{len(digits) - len(significant) - places}"
    return scientific if len(plain) > 12 and len(scientific) < len(plain) else plain


# ---------------------------------------------------------------------------------------------------- public


def _walk(node: Node) -> Iterator[Node]:
    yield node
    if isinstance(node, Call):
        yield from _walk(node.argument)
    elif isinstance(node, Unary):
        yield from _walk(node.operand)
    elif isinstance(node, Power):
        yield from _walk(node.base)
        yield from _walk(node.exponent)
    elif isinstance(node, (Sum, Product)):
        yield from _walk(node.first)
        for link in node.rest:
            yield from _walk(link.operand)


@dataclass(frozen=True)
class Expression:
    """A parsed expression (immutable), evaluated exactly as often as needed; ``key`` names it in errors.

    >>> alpha = parse_expression("3/8 + (3/8 + cos(2*pi/n)/4)**2", "parameters.a")
    >>> alpha.evaluate(3), alpha.evaluate(6)
    (7/16, 5/8)
    >>> parse_expression("2*cos(pi/n)**2 - 1 - cos(2*pi/n)", "k").evaluate(7)
    0
    >>> w = parse_expression("a/n + cos(2*pi*j/n)/8", "w", ["a"], allow_j=True)
    >>> w.evaluate(4, 0, {"a": fmpq(1, 2)}), w.names() == {"a", "n", "j"}
    (1/4, True)
    """

    key: str
    root: Node

    def evaluate(self, n: int, j: int | None = None, parameters: Mapping[str, Exact] | None = None) -> Exact:
        """The exact value at valence n (neighbour index j; parameter values as evaluated by Parameters.values).

        A rational comes back as fmpq, anything else as a Cyclo in the least common field of its cosines and
        sines, cos(pi p/q) = (zeta_2q^p + zeta_2q^-p)/2 and sin x = cos(x - pi/2) exactly;
        ExpressionError (with key and column) for division by zero, a bad exponent or a bad cos/sin argument.
        """
        return _Evaluation(self.key, n, j, parameters or {}).value(self.root)

    def value_in(
        self, order: int, n: int, j: int | None = None, parameters: Mapping[str, Exact] | None = None
    ) -> Cyclo:
        """The value as an element of Q(zeta_order), exactly; ExpressionError when it does not lie in that field."""
        value = self.evaluate(n, j, parameters)
        placed = in_field(value, order)
        if placed is None:
            raise ExpressionError(
                f"{self.key} ({_point(n, j)}): the value is not in Q(zeta_{order}) "
                f"(it is in Q(zeta_{field_order(value)}))"
            )
        return placed

    def names(self) -> frozenset[str]:
        """The variables the expression uses: n, j and parameter names (not pi, cos, sin)."""
        return frozenset(node.name for node in _walk(self.root) if isinstance(node, Name) and node.name != "pi")

    def canonical(self) -> str:
        """A canonical text: minimal parentheses, spaces around + and - only; it parses back to the same tree."""
        return _text(self.root)

    def __str__(self) -> str:
        return self.canonical()


def parse_expression(text: str, key: str, parameters: Collection[str] = (), allow_j: bool = False) -> Expression:
    """Parse ``text`` (the value of scheme-file key ``key``) without eval, in time and depth bounded by the limits
    above; names are n, pi (inside cos/sin), the given parameters and, when ``allow_j``, j. ExpressionError names
    the key and the 1-based column."""
    length = len(text) - sum(text.count(c) for c in _WHITESPACE)
    if length > MAX_LENGTH:
        raise ExpressionError(
            f"{key}: the expression has {length} characters (at most {MAX_LENGTH} are accepted, not counting spaces)"
        )
    if not length:
        raise ExpressionError(f"{key}: the expression is empty")
    return Expression(key, _Parser(text, key, parameters, allow_j).whole())


def dependency_order(uses: Mapping[str, Collection[str]], key: str = "parameters") -> tuple[str, ...]:
    """The names of ``uses`` (name -> names it uses; others are ignored) ordered so that each comes after every
    name it uses (Kahn's algorithm, stable in the mapping's order); ExpressionError naming a cycle if there is one."""
    depends = {name: sorted(set(used) & uses.keys()) for name, used in uses.items()}
    waiting = {name: len(used) for name, used in depends.items()}
    users: dict[str, list[str]] = {name: [] for name in uses}
    for name, used in depends.items():
        for other in used:
            users[other].append(name)
    ready = [name for name in uses if not waiting[name]]
    order: list[str] = []
    while ready:
        name = ready.pop(0)
        order.append(name)
        for user in users[name]:
            waiting[user] -= 1
            if not waiting[user]:
                ready.append(user)
    if len(order) == len(uses):
        return tuple(order)
    placed = set(order)
    path = [next(name for name in uses if name not in placed)]
    while path.count(path[-1]) < 2:
        path.append(next(other for other in depends[path[-1]] if other not in placed))
    cycle = path[path.index(path[-1]) :]
    raise ExpressionError(f"{key}.{cycle[0]}: the parameters depend on each other in a cycle: {' -> '.join(cycle)}")


@dataclass(frozen=True)
class Parameters:
    """Named parameter expressions in dependency order; each may use n and other parameters, never j."""

    definitions: tuple[tuple[str, Expression], ...] = ()

    @property
    def names(self) -> tuple[str, ...]:
        """The parameter names, in dependency order."""
        return tuple(name for name, _ in self.definitions)

    def values(self, n: int) -> dict[str, Exact]:
        """Every parameter's exact value at valence n, each computed once from those it depends on."""
        values: dict[str, Exact] = {}
        for name, expression in self.definitions:
            values[name] = expression.evaluate(n, None, values)
        return values


def parse_parameters(texts: Mapping[str, str], key: str = "parameters") -> Parameters:
    """Parse the table ``key`` of parameter expressions (name -> text) and order it by dependency."""
    for name in texts:
        if not _IDENTIFIER.fullmatch(name):
            raise ExpressionError(f"{key}: {name!r} is not a parameter name (letters, digits and _, not first a digit)")
        if name in RESERVED:
            raise ExpressionError(f"{key}: {name!r} is reserved and cannot name a parameter")
    parsed = {name: parse_expression(text, f"{key}.{name}", texts.keys()) for name, text in texts.items()}
    order = dependency_order({name: expression.names() for name, expression in parsed.items()}, key)
    return Parameters(tuple((name, parsed[name]) for name in order))


__all__ = [
    "FUNCTIONS",
    "MAX_DECIMAL_EXPONENT",
    "MAX_DEPTH",
    "MAX_DIGITS",
    "MAX_EXPONENT",
    "MAX_FIELD_ORDER",
    "MAX_INVERSE_WORK",
    "MAX_LENGTH",
    "MAX_POWER_BITS",
    "MAX_VALUE_SIZE",
    "RESERVED",
    "Angle",
    "Call",
    "Expression",
    "ExpressionError",
    "Name",
    "Node",
    "Number",
    "Operation",
    "Parameters",
    "Power",
    "Product",
    "Sum",
    "Unary",
    "dependency_order",
    "parse_expression",
    "parse_parameters",
]
