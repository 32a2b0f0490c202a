"""Scheme-file expressions: exact values against mpmath, exact identities, every error, bounded parsing."""

from __future__ import annotations

import time
from collections.abc import Callable

import mpmath
import pytest
from flint import fmpq
from hypothesis import given, settings
from hypothesis import strategies as st

from rigsub.exact.cyclotomic import (
    Cyclo,
    CyclotomicField,
    Exact,
    descend,
    embed,
    exact_is_real,
    field_order,
    in_field,
)
from rigsub.kernel.errors import RigsubError
from rigsub.schemes.expressions import (
    ExpressionError,
    Parameters,
    dependency_order,
    parse_expression,
    parse_parameters,
)
from rigsub.schemes.loop import loop_alpha

KEY = "extraordinary.vertex.edge"
TOLERANCE = mpmath.mpf(10) ** -50


def mp_of(x: Exact) -> mpmath.mpc:
    """An exact value at 60 digits, from its representation sum c_e zeta_N^e, by mpmath (not by flint's balls)."""
    if not isinstance(x, Cyclo):
        return mpmath.mpc(mpmath.mpf(int(x.p)) / int(x.q))
    zeta = mpmath.expjpi(mpmath.mpf(2) / x.field.order)
    return mpmath.polyval([mpmath.mpf(int(c.p)) / int(c.q) for c in x.poly.coeffs()], zeta, asc=True)


def close(x: Exact, reference: mpmath.mpf) -> bool:
    return bool(abs(mp_of(x) - reference) <= TOLERANCE * (1 + abs(reference)))


def error_of(text: str, n: int = 5, j: int | None = None, allow_j: bool = False, parameters: dict | None = None) -> str:
    with pytest.raises(ExpressionError) as caught:
        parse_expression(text, KEY, (parameters or {}).keys(), allow_j).evaluate(n, j, parameters)
    return str(caught.value)


pi, cos, sin = mpmath.pi, mpmath.cos, mpmath.sin


def mp_alpha(n: int) -> mpmath.mpf:
    return mpmath.mpf(3) / 8 + (mpmath.mpf(3) / 8 + cos(2 * pi / n) / 4) ** 2


PARAMETERS = {"a": "3/8 + (3/8 + cos(2*pi/n)/4)**2", "theta": "1/7", "b": "a*theta - 1/n"}

# (expression, mpmath reference (n, j) -> value), every one with the parameters above and j = 0..n-1
VALUES: list[tuple[str, Callable[[int, int], mpmath.mpf]]] = [
    ("cos(2*pi*j/n)", lambda n, j: cos(2 * pi * j / n)),
    ("sin(2*pi*j/n)", lambda n, j: sin(2 * pi * j / n)),
    ("cos(pi/n)", lambda n, j: cos(pi / n)),
    ("sin(pi/n)*cos(pi*j/n)", lambda n, j: sin(pi / n) * cos(pi * j / n)),
    ("a/n + cos(2*pi*j/n)/8", lambda n, j: mp_alpha(n) / n + cos(2 * pi * j / n) / 8),
    ("(1 - a)/n", lambda n, j: (1 - mp_alpha(n)) / n),
    ("b**2 - a", lambda n, j: (mp_alpha(n) / 7 - mpmath.mpf(1) / n) ** 2 - mp_alpha(n)),
    (
        "cos(2*pi*j/n)**3 - 2*sin(4*pi*j/n)**2 + 1/(2 + cos(pi*j/n))",
        lambda n, j: cos(2 * pi * j / n) ** 3 - 2 * sin(4 * pi * j / n) ** 2 + 1 / (2 + cos(pi * j / n)),
    ),
    ("(cos(2*pi/n) + 2)**-2", lambda n, j: (cos(2 * pi / n) + 2) ** -2),
    ("sin(3*pi/4)*cos(pi*(2*j + 1)/(2*n))", lambda n, j: sin(3 * pi / 4) * cos(pi * (2 * j + 1) / (2 * n))),
    (
        "0.25*cos(2*pi*j/n)*sin(2*pi*j/n) - 1e-2",
        lambda n, j: cos(2 * pi * j / n) * sin(2 * pi * j / n) / 4 - mpmath.mpf(1) / 100,
    ),
    ("cos(2*pi*j/n + pi/3) + sin(pi*j/4)", lambda n, j: cos(2 * pi * j / n + pi / 3) + sin(pi * j / 4)),
    ("sin(pi*theta*j)/(n - theta)", lambda n, j: sin(pi * j / 7) / (n - mpmath.mpf(1) / 7)),
    ("-sin(-pi*j/n)**n/2**(n - 30)", lambda n, j: -(sin(-pi * j / n) ** n) / mpmath.mpf(2) ** (n - 30)),
]


@pytest.mark.parametrize(("text", "reference"), VALUES, ids=[t for t, _ in VALUES])
def test_values_match_mpmath(text: str, reference: Callable[[int, int], mpmath.mpf]) -> None:
    parameters = parse_parameters(PARAMETERS)
    expression = parse_expression(text, KEY, parameters.names, allow_j=True)
    for n in range(3, 41):
        values = parameters.values(n)
        for j in range(n):
            value = expression.evaluate(n, j, values)
            assert close(value, reference(n, j)), (text, n, j, value)
            assert exact_is_real(value)
            assert isinstance(value, fmpq) or value.rational() is None  # rationals come back as fmpq


def test_loop_alpha_is_exactly_loops() -> None:
    alpha = parse_expression("3/8 + (3/8 + cos(2*pi/n)/4)**2", "parameters.a")
    for n in range(3, 101):
        value = alpha.evaluate(n)
        assert alpha.value_in(n, n) == loop_alpha(n)
        assert close(value, mp_alpha(n))
    assert alpha.evaluate(3) == fmpq(7, 16)
    assert alpha.evaluate(6) == fmpq(5, 8)
    assert field_order(alpha.evaluate(10)) == 5  # the least field: Q(zeta_10) = Q(zeta_5)


def test_sum_of_cosines_over_a_ring_is_zero() -> None:
    cosine = parse_expression("cos(2*pi*j/n)", KEY, allow_j=True)
    for n in range(3, 41):
        total = sum((cosine.value_in(n, n, j) for j in range(n)), CyclotomicField.of(n).zeta(0) * 0)
        assert total == 0
        shifted = sum((cosine.value_in(n, n, j + 1) for j in range(n)), CyclotomicField.of(n).zeta(0) * 0)
        assert shifted == 0


def test_pythagoras_is_exact() -> None:
    identity = parse_expression("cos(2*pi*j/n)**2 + sin(2*pi*j/n)**2", KEY, allow_j=True)
    half_angle = parse_expression("2*cos(pi/n)**2 - 1 - cos(2*pi/n)", KEY)
    for n in range(3, 41):
        assert half_angle.evaluate(n) == 0
        for j in range(n):
            value = identity.evaluate(n, j)
            assert isinstance(value, fmpq) and value == 1


def test_cos_pi_over_n_for_even_and_odd_n() -> None:
    expression = parse_expression("cos(pi/n)", KEY)
    for n in range(3, 41):
        value = expression.evaluate(n)
        if n % 2:  # cos(pi/n) = -cos(2 pi (n-1)/2 / n), in Q(zeta_n)
            assert expression.value_in(n, n) == -CyclotomicField.of(n).cos2pi((n - 1) // 2)
        else:  # in Q(zeta_2n) and, but for n = 2, not in Q(zeta_n)
            assert expression.value_in(2 * n, n) == CyclotomicField.of(2 * n).cos2pi(1)
            with pytest.raises(ExpressionError, match=rf"is not in Q\(zeta_{n}\)"):
                expression.value_in(n, n)
        assert close(value, cos(pi / n))
    assert expression.evaluate(3) == fmpq(1, 2)  # cos(pi/3)
    assert parse_expression("cos(pi/4)**2", KEY).evaluate(3) == fmpq(1, 2)


def test_special_angles() -> None:
    cases = {
        "cos(0*pi)": fmpq(1),
        "cos(pi)": fmpq(-1),
        "sin(pi)": fmpq(0),
        "sin(pi/2)": fmpq(1),
        "sin(-pi/2)": fmpq(-1),
        "cos(pi/2)": fmpq(0),
        "sin(pi/6)": fmpq(1, 2),
        "cos(2*pi/3)": fmpq(-1, 2),
        "cos(101*pi)": fmpq(-1),
        "sin(7*pi/6)": fmpq(-1, 2),
        "cos(pi*cos(pi/3))": fmpq(0),  # the argument is a rational multiple of pi after evaluation
        "sin(pi/3)**2": fmpq(3, 4),
        "sin(pi/5)**2 + cos(pi/5)**2": fmpq(1),
    }
    for text, expected in cases.items():
        value = parse_expression(text, KEY).evaluate(4)
        assert isinstance(value, fmpq) and value == expected, text


def test_decimals_and_integers_are_exact() -> None:
    cases = {
        "0.1*3": fmpq(3, 10),
        "0.375": fmpq(3, 8),
        "1e-3": fmpq(1, 1000),
        "2.5E+2": fmpq(250),
        ".5": fmpq(1, 2),
        "5.": fmpq(5),
        "0.1 + 0.2 - 0.3": fmpq(0),
        "3/8": fmpq(3, 8),
        "2**(-3)": fmpq(1, 8),
        "(-2)**3": fmpq(-8),
        "-2**2": fmpq(-4),
        "2**3**2": fmpq(512),
        "2**n": fmpq(32),
        "12345678901234567890123456789 * 10": fmpq(123456789012345678901234567890),
        "1e100/1e99": fmpq(10),
        "+-+1": fmpq(-1),
        "1/2/2": fmpq(1, 4),
        "1 - 2 - 3": fmpq(-4),
    }
    for text, expected in cases.items():
        value = parse_expression(text, KEY).evaluate(5)
        assert isinstance(value, fmpq) and value == expected, text


def test_long_flat_sums_and_products_evaluate_without_deep_recursion() -> None:
    assert parse_expression("+".join(["1"] * 999), KEY).evaluate(3) == 999
    assert parse_expression("*".join(["n"] * 999), KEY).evaluate(1) == 1


ERRORS = [
    ("b + 1", {}, f"{KEY}: unknown name 'b' at column 1 (accepted: n, pi, cos, sin)"),
    ("a + b", {"a": fmpq(1)}, f"{KEY}: unknown name 'b' at column 5 (accepted: n, pi, cos, sin and the parameter a)"),
    (
        "(1 - a)/b2",
        {"a": fmpq(1), "c": fmpq(2)},
        f"{KEY}: unknown name 'b2' at column 9 (accepted: n, pi, cos, sin and the parameters a, c)",
    ),
    ("1 +", {}, f"{KEY}: dangling operator '+' at column 3"),
    ("(1 + )*2", {}, f"{KEY}: dangling operator '+' at column 4"),
    ("2**", {}, f"{KEY}: dangling operator '**' at column 2"),
    ("* 2", {}, f"{KEY}: unexpected '*' at column 1 (expected a number, a name or '(')"),
    ("(1 + 2", {}, f"{KEY}: unclosed '(' at column 1"),
    ("cos(pi/n", {}, f"{KEY}: unclosed '(' at column 4"),
    ("(", {}, f"{KEY}: unclosed '(' at column 1"),
    ("1 + 2)", {}, f"{KEY}: unmatched ')' at column 6"),
    (")", {}, f"{KEY}: unmatched ')' at column 1"),
    ("()", {}, f"{KEY}: empty parentheses at column 1"),
    ("cos()", {}, f"{KEY}: empty parentheses at column 4"),
    ("2n", {}, f"{KEY}: missing operator before 'n' at column 2 (products are written with *)"),
    ("(1 2)", {}, f"{KEY}: missing operator before '2' at column 4 (products are written with *)"),
    ("n^2", {}, f"{KEY}: unexpected character '^' at column 2 (powers are written **)"),
    ("n % 2", {}, f"{KEY}: unexpected character '%' at column 3 (accepted: numbers, names, + - * / ** ( ))"),
    ("", {}, f"{KEY}: the expression is empty"),
    ("  \t", {}, f"{KEY}: the expression is empty"),
    ("j/n", {}, f"{KEY}: the neighbour index j at column 1 is not accepted here (only in per-neighbour weights)"),
    ("pi/n", {}, f"{KEY}: pi at column 1 is accepted only inside cos(...) and sin(...)"),
    ("cos", {}, f"{KEY}: cos at column 1 must be called as cos(...)"),
    ("exp(1)", {}, f"{KEY}: unknown function 'exp' at column 1 (accepted functions: cos, sin)"),
    ("a(1)", {"a": fmpq(1)}, f"{KEY}: unknown function 'a' at column 1 (accepted functions: cos, sin)"),
    (
        "1 + sqrt(2)",
        {},
        f"{KEY}: sqrt at column 5 is not supported: a square root is not exact in a cyclotomic field "
        "(accepted functions: cos, sin of rational multiples of pi)",
    ),
    ("1/(n - 5)", {}, f"{KEY} (n = 5): division by zero at column 2"),
    ("1 + 1/(cos(pi/3) - 0.5)", {}, f"{KEY} (n = 5): division by zero at column 6"),
    ("(cos(2*pi/5) + cos(4*pi/5) + 1/2)**-1", {}, f"{KEY} (n = 5): negative power of zero at column 34"),
    ("0**-1", {}, f"{KEY} (n = 5): negative power of zero at column 2"),
    ("2**(1/2)", {}, f"{KEY} (n = 5): the exponent at column 2 is not an integer (it is 1/2)"),
    ("2**cos(pi/5)", {}, f"{KEY} (n = 5): the exponent at column 2 is not an integer (it is irrational)"),
    ("2**a", {"a": fmpq(3, 2)}, f"{KEY} (n = 5): the exponent at column 2 is not an integer (it is 3/2)"),
    ("2**20000", {}, f"{KEY} (n = 5): the exponent 20000 at column 2 is too large (at most 10000 in magnitude)"),
    (
        "(3**1000)**100",
        {},
        f"{KEY} (n = 5): the power at column 10 would have about 158500 bits (at most 100000 are accepted)",
    ),
    (
        "cos(1)",
        {},
        f"{KEY} (n = 5): the argument of cos at column 1 is not a rational multiple of pi (it has a term without pi)",
    ),
    (
        "sin(pi + 1)",
        {},
        f"{KEY} (n = 5): the argument of sin at column 1 is not a rational multiple of pi (it has a term without pi)",
    ),
    (
        "cos(cos(pi/n))",
        {},
        f"{KEY} (n = 5): the argument of cos at column 1 is not a rational multiple of pi (it has a term without pi)",
    ),
    (
        "cos(a)",
        {"a": fmpq(1, 3)},
        f"{KEY} (n = 5): the argument of cos at column 1 is not a rational multiple of pi (it has a term without pi)",
    ),
    (
        "1 + cos(pi*cos(pi/n))",
        {},
        f"{KEY} (n = 5): the argument of cos at column 5 is not a rational multiple of pi "
        "(the multiple of pi is irrational)",
    ),
    ("cos(pi*pi)", {}, f"{KEY} (n = 5): pi times pi at column 7 is not a rational multiple of pi"),
    ("cos(pi**2)", {}, f"{KEY} (n = 5): a power of pi at column 7 is not a rational multiple of pi"),
    ("cos(1/pi)", {}, f"{KEY} (n = 5): division by a multiple of pi at column 6 (pi may only multiply)"),
    ("cos(2**pi)", {}, f"{KEY} (n = 5): the exponent at column 6 is not an integer (it is a multiple of pi)"),
    (
        "cos(pi/1000003)",
        {},
        f"{KEY} (n = 5): cos at column 1 needs Q(zeta_1000003) (at most Q(zeta_100000) is accepted)",
    ),
    (
        "cos(2*pi/997)*cos(2*pi/991)",
        {},
        f"{KEY} (n = 5): the operation at column 14 needs Q(zeta_988027) (at most Q(zeta_100000) is accepted)",
    ),
    ("1" * 1001, {}, f"{KEY}: the number at column 1 has 1001 significant digits (at most 1000 are accepted)"),
    ("2 + 1e101", {}, f"{KEY}: the number at column 5 has decimal exponent 101 (at most 100 in magnitude is accepted)"),
    ("0.5e-100", {}, f"{KEY}: the number at column 1 has decimal exponent -101 (at most 100 in magnitude is accepted)"),
]


@pytest.mark.parametrize(("text", "parameters", "message"), ERRORS, ids=[t for t, _, _ in ERRORS])
def test_errors_name_the_key_and_the_column(text: str, parameters: dict, message: str) -> None:
    assert error_of(text, parameters=parameters) == message


def test_expression_errors_are_user_errors() -> None:
    assert issubclass(ExpressionError, RigsubError)


def test_j_is_accepted_where_the_caller_allows_it() -> None:
    expression = parse_expression("j/n", KEY, allow_j=True)
    assert expression.evaluate(5, 2) == fmpq(2, 5)
    assert error_of("1/(j - 2)", j=2, allow_j=True) == f"{KEY} (n = 5, j = 2): division by zero at column 2"
    assert error_of("j", allow_j=True) == f"{KEY} (n = 5): j at column 1 needs a neighbour index, and none was given"
    unknown = error_of("k", allow_j=True, parameters={"a": fmpq(1)})
    assert unknown == f"{KEY}: unknown name 'k' at column 1 (accepted: n, j, pi, cos, sin and the parameter a)"


def test_missing_parameter_value() -> None:
    expression = parse_expression("a + 1", KEY, ["a"])
    with pytest.raises(ExpressionError, match=r"^extraordinary.vertex.edge \(n = 3\): no value for the parameter 'a'"):
        expression.evaluate(3)


def test_bounds_reject_huge_inputs_quickly() -> None:
    too_long = "characters (at most 1000000 are accepted, not counting spaces)"
    cases = {
        "1+" * 600_000 + "1": f"{KEY}: the expression has 1200001 {too_long}",
        "(" * 10_000 + "1" + ")" * 10_000: f"{KEY}: nesting deeper than 50 levels at column 51",
        "(" * 60 + "1" + ")" * 60: f"{KEY}: nesting deeper than 50 levels at column 51",
        "-" * 60 + "1": f"{KEY}: nesting deeper than 50 levels at column 51",
        "2**" * 60 + "2": f"{KEY}: nesting deeper than 50 levels at column 152",
        "cos(" * 60 + "pi" + ")" * 60: f"{KEY}: nesting deeper than 50 levels at column 204",
    }
    for text, message in cases.items():
        start = time.perf_counter()
        with pytest.raises(ExpressionError) as caught:
            parse_expression(text, KEY)
        assert time.perf_counter() - start < 0.5
        assert str(caught.value) == message
    deep = "(" * 50 + "n" + ")" * 50
    assert parse_expression(deep, KEY).evaluate(4) == 4
    spaced = " " * 100_000 + "n"
    assert parse_expression(spaced, KEY).evaluate(4) == 4


# ------------------------------------------------------------------------------------------ names, canonical text


def test_names_report_what_is_used() -> None:
    expression = parse_expression("a/n + cos(2*pi*j/n)/8 + b**2", KEY, ["a", "b", "c"], allow_j=True)
    assert expression.names() == {"a", "b", "n", "j"}
    assert parse_expression("3/8", KEY).names() == frozenset()


CANONICAL = {
    "3/8 + (3/8 + cos(2*pi/n)/4)**2": "3/8 + (3/8 + cos(2*pi/n)/4)**2",
    "  ( 1-a )/ n ": "(1 - a)/n",
    "((a))": "a",
    "2 ** - 3": "2**-3",
    "a - (b - c)": "a - (b - c)",
    "(a - b) - c": "a - b - c",
    "(a*b)*c": "a*b*c",
    "a*(b*c)": "a*(b*c)",
    "a/(b/c)": "a/(b/c)",
    "-(a + b)": "-(a + b)",
    "(-a)**2": "(-a)**2",
    "-a**2": "-a**2",
    "a**(b**c)": "a**b**c",
    "(a**b)**c": "(a**b)**c",
    "a*-b": "a*-b",
    "a + -b": "a + -b",
    "0.50": "0.5",
    "1e-3": "0.001",
    "1000": "1000",
    "1e40": "1e40",
    "0.00000000000000000025": "25e-20",
    "007": "7",
    "1.5e3": "1500",
}


@pytest.mark.parametrize(("text", "canonical"), CANONICAL.items())
def test_canonical_text(text: str, canonical: str) -> None:
    expression = parse_expression(text, KEY, ["a", "b", "c"])
    assert expression.canonical() == canonical
    assert parse_expression(canonical, KEY, ["a", "b", "c"]).root == expression.root


# ------------------------------------------------------------------------------------------ parameters


def test_parameters_in_dependency_order() -> None:
    parameters = parse_parameters({"c": "b + a", "b": "2*a", "a": "1/n", "d": "7"})
    assert parameters.names == ("a", "d", "b", "c")
    assert parameters.values(4) == {"a": fmpq(1, 4), "d": 7, "b": fmpq(1, 2), "c": fmpq(3, 4)}
    assert Parameters().values(4) == {}
    assert dependency_order({"x": {"n", "y"}, "y": set()}) == ("y", "x")


def test_parameter_errors() -> None:
    def message(texts: dict[str, str]) -> str:
        with pytest.raises(ExpressionError) as caught:
            parse_parameters(texts)
        return str(caught.value)

    assert message({"a": "b + 1", "b": "c", "c": "2*a"}) == (
        "parameters.a: the parameters depend on each other in a cycle: a -> b -> c -> a"
    )
    assert message({"z": "1", "a": "a/2"}) == "parameters.a: the parameters depend on each other in a cycle: a -> a"
    assert message({"a": "j"}) == (
        "parameters.a: the neighbour index j at column 1 is not accepted here (only in per-neighbour weights)"
    )
    assert (
        message({"a": "x"})
        == "parameters.a: unknown name 'x' at column 1 (accepted: n, pi, cos, sin and the parameter a)"
    )
    assert message({"n": "3"}) == "parameters: 'n' is reserved and cannot name a parameter"
    assert message({"cos": "3"}) == "parameters: 'cos' is reserved and cannot name a parameter"
    assert message({"2a": "3"}) == "parameters: '2a' is not a parameter name (letters, digits and _, not first a digit)"
    parameters = parse_parameters({"a": "1/(n - 3)"})
    with pytest.raises(ExpressionError, match=r"^parameters\.a \(n = 3\): division by zero at column 2$"):
        parameters.values(3)


# ------------------------------------------------------------------------------------------ fields


def test_embedding_and_descent_are_exact_inverses() -> None:
    for low, high in [(1, 12), (3, 36), (4, 24), (5, 10), (5, 15), (6, 30), (7, 126), (8, 40), (9, 45)]:
        field = CyclotomicField.of(low)
        x = field.from_exponents({e: fmpq(e * e - 3, e + 1) for e in range(low)})
        lifted = embed(x, high)
        assert lifted.field.order == high
        assert descend(lifted, low) == x
        assert in_field(lifted, low) == x
        with mpmath.workdps(60):
            assert abs(mp_of(lifted) - mp_of(x)) < TOLERANCE * (1 + abs(mp_of(x)))
        zeta = CyclotomicField.of(high).zeta(1)
        if CyclotomicField.of(high).degree > field.degree:  # negative control: then zeta_high is not in Q(zeta_low)
            assert descend(zeta + lifted, low) is None
            assert in_field(zeta + lifted, low) is None
        else:  # Q(zeta_2m) = Q(zeta_m) for odd m
            assert embed(descend(zeta + lifted, low), high) == zeta + lifted
    assert in_field(fmpq(2, 3), 7) == fmpq(2, 3)
    assert in_field(CyclotomicField.of(8).cos2pi(1), 4) is None  # sqrt(2)/2 is not in Q(i)
    assert in_field(CyclotomicField.of(8).cos2pi(1) ** 2, 4) == fmpq(1, 2)
    with pytest.raises(ValueError, match="not a subfield"):
        embed(CyclotomicField.of(6).zeta(1), 9)


def test_realness_is_decided_exactly() -> None:
    assert exact_is_real(fmpq(1, 3))
    assert exact_is_real(CyclotomicField.of(7).cos2pi(2))
    assert not exact_is_real(CyclotomicField.of(5).zeta(1))  # negative control
    assert not exact_is_real(CyclotomicField.of(12).zeta(3))  # i


# ------------------------------------------------------------------------------------------ random expressions

ANGLES = st.sampled_from(
    [
        ("2*pi*j/n", lambda n, j: 2 * pi * j / n),
        ("pi/n", lambda n, j: pi / n),
        ("pi*(2*j + 1)/n", lambda n, j: pi * (2 * j + 1) / n),
        ("3*pi/4", lambda n, j: 3 * pi / 4),
        ("pi*theta", lambda n, j: pi / 7),
        ("-pi*j/(n + 1) + pi/3", lambda n, j: -pi * j / (n + 1) + pi / 3),
    ]
)
LEAVES = st.one_of(
    st.integers(0, 9).map(lambda k: (str(k), lambda n, j, k=k: mpmath.mpf(k))),
    st.sampled_from(
        [
            ("0.125", lambda n, j: mpmath.mpf(1) / 8),
            ("1e-1", lambda n, j: mpmath.mpf(1) / 10),
            ("n", lambda n, j: mpmath.mpf(n)),
            ("j", lambda n, j: mpmath.mpf(j)),
            ("a", lambda n, j: mp_alpha(n)),
        ]
    ),
    st.tuples(st.sampled_from(["cos", "sin"]), ANGLES).map(
        lambda f: (f"{f[0]}({f[1][0]})", lambda n, j, f=f: getattr(mpmath, f[0])(f[1][1](n, j)))
    ),
)
NONZERO = st.sampled_from(
    [
        ("3", lambda n, j: mpmath.mpf(3)),
        ("n", lambda n, j: mpmath.mpf(n)),
        ("(2 + cos(2*pi*j/n))", lambda n, j: 2 + cos(2 * pi * j / n)),
        ("(n - sin(pi/n))", lambda n, j: n - sin(pi / n)),
    ]
)


def _combine(children: st.SearchStrategy) -> st.SearchStrategy:
    def binary(op: str) -> st.SearchStrategy:
        def build(pair: tuple) -> tuple:
            (ta, fa), (tb, fb) = pair
            functions = {
                "+": lambda n, j: fa(n, j) + fb(n, j),
                "-": lambda n, j: fa(n, j) - fb(n, j),
                "*": lambda n, j: fa(n, j) * fb(n, j),
            }
            return f"({ta} {op} {tb})", functions[op]

        return st.tuples(children, children).map(build)

    divided = st.tuples(children, NONZERO).map(
        lambda p: (f"{p[0][0]}/{p[1][0]}", lambda n, j: p[0][1](n, j) / p[1][1](n, j))
    )
    powered = st.tuples(children, st.integers(0, 3)).map(
        lambda p: (f"({p[0][0]})**{p[1]}", lambda n, j: p[0][1](n, j) ** p[1])
    )
    inverted = st.tuples(NONZERO, st.integers(-3, -1)).map(
        lambda p: (f"{p[0][0]}**({p[1]})", lambda n, j: p[0][1](n, j) ** p[1])
    )
    negated = children.map(lambda c: (f"-{c[0]}", lambda n, j: -c[1](n, j)))
    return st.one_of(binary("+"), binary("-"), binary("*"), divided, powered, inverted, negated)


EXPRESSIONS = st.recursive(LEAVES, _combine, max_leaves=8)


@settings(max_examples=150, deadline=None)
@given(expression=EXPRESSIONS, n=st.integers(3, 24), data=st.data())
def test_random_expressions_agree_with_mpmath(expression: tuple, n: int, data: st.DataObject) -> None:
    text, reference = expression
    j = data.draw(st.integers(0, n - 1))
    parameters = parse_parameters({"a": PARAMETERS["a"], "theta": "1/7"})
    parsed = parse_expression(text, KEY, parameters.names, allow_j=True)
    values = parameters.values(n)
    value = parsed.evaluate(n, j, values)
    assert close(value, reference(n, j)), (text, n, j)
    assert exact_is_real(value)
    again = parse_expression(parsed.canonical(), KEY, parameters.names, allow_j=True)
    assert again.root == parsed.root
    assert again.canonical() == parsed.canonical()
