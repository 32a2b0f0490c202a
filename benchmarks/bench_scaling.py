"""Scaling of one valence to n = 10 000: the spectrum, the map stage and the certificate against the float64
baseline of the same blocks (benchmarks/baseline.py), with the fitted exponent k of t ~ n^k (n >= 100).

Per valence n (caches warm, CPU seconds, median of ``--repeats``; at n >= 3000 of 2):
- spectrum: ``analyse_spectrum`` (what ``rigsub spectrum SCHEME --valence n`` does per valence);
- certify: ``certify_valence`` (spectrum, eigenvector, characteristic map, regularity, injectivity, shape);
- map stage: the same with the matrix (and its rules) and its analysed spectrum handed in (eigenvector, map, its
  proofs, shape);
- certificate: building and writing its JSON text (the sweep stores it);
- float64: the baseline program's eig of every block j = 0..n/2 of the same valence.
Issue 14's expectation: the spectrum O(n) with a small constant, the map O(1).

    python benchmarks/bench_scaling.py [--scheme loop] [--valences 10,30,100,300,1000,3000,10000] [--repeats 3]
"""

from __future__ import annotations

import argparse
import contextlib
import math
import statistics
from collections.abc import Iterator

from baseline import FloatProgram
from timing import fit_line, machine, samples

import rigsub.analysis.certify as pipeline
from rigsub.analysis.certify import DEFAULT_DEPTH, CertifyResult, certify_valence
from rigsub.analysis.spectrum import analyse_matrix, analyse_spectrum, scheme_matrix
from rigsub.certificate import build_certificate
from rigsub.kernel.balls import DEFAULT_PRECISION
from rigsub.kernel.model import dumps
from rigsub.schemes import Scheme, get_scheme


def certify(scheme: Scheme, n: int) -> CertifyResult:
    """certify_valence at the default precision, depth and method."""
    return certify_valence(scheme, n, prec=DEFAULT_PRECISION, max_prec=None, depth=DEFAULT_DEPTH, method="auto")


@contextlib.contextmanager
def spectrum_given(scheme: Scheme, n: int) -> Iterator[None]:
    """Within: certify_valence at valence n takes its matrix (with the rules it is built from) and analysed spectrum
    from this precomputation."""
    matrix = scheme_matrix(scheme, n)
    analysed = analyse_matrix(scheme, matrix, DEFAULT_PRECISION)
    saved = pipeline.scheme_matrix, pipeline.analyse_matrix
    pipeline.scheme_matrix = lambda *args: matrix  # type: ignore[assignment]
    pipeline.analyse_matrix = lambda *args: analysed  # type: ignore[assignment]
    try:
        yield
    finally:
        pipeline.scheme_matrix, pipeline.analyse_matrix = saved


def exponent(ns: list[int], ts: list[float]) -> str:
    """'k (R²)' of the least-squares fit log t = c + k log n over n >= 100."""
    points = [(math.log(n), math.log(t)) for n, t in zip(ns, ts, strict=True) if n >= 100 and t > 0]
    if len(points) < 2:
        return "-"
    _, k, r2 = fit_line([x for x, _ in points], [y for _, y in points])
    return f"{k:.2f} (R² {r2:.3f})"


def main_bench() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scheme", default="loop")
    parser.add_argument("--valences", default="10,30,100,300,1000,3000,10000")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    scheme = get_scheme(args.scheme)
    ns = [int(v) for v in args.valences.split(",")]
    print(f"machine: {machine()}\n")
    certify(scheme, 5)  # warm: the symbol's factorisation, once per process
    rows = [
        f"| ratio to float64 (spectrum) | n | `{args.scheme}` spectrum | per block | map stage | certificate JSON | "
        "certify (whole) | float64 eig of every block |",
        "|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    spectrum_t, map_t, float_t, cert_t = [], [], [], []
    for n in ns:
        repeats = args.repeats if n < 3000 else 2
        program = FloatProgram(args.scheme, [n])
        t_spec, t_cert, t_map, t_float, t_json = [], [], [], [], []
        for _ in range(repeats):
            t_spec += samples(lambda n=n: analyse_spectrum(scheme, n), 1)
            t_cert += samples(lambda n=n: certify(scheme, n), 1)
            with spectrum_given(scheme, n):
                t_map += samples(lambda n=n: certify(scheme, n), 1)
            result = certify(scheme, n)
            t_json += samples(lambda r=result: dumps(build_certificate(r, scheme.patch_layout).to_json()), 1)
            t_float.append(program.seconds())
        assert result.verdict == "certified", (n, result.reason)
        s, c, m, f, j = (statistics.median(v) for v in (t_spec, t_cert, t_map, t_float, t_json))
        blocks = n // 2 + 1
        spectrum_t.append(s)
        map_t.append(m)
        float_t.append(f)
        cert_t.append(c)
        rows.append(
            f"| **{s / f:.2f}** | {n} | {1e3 * s:.1f} ms | {1e6 * s / blocks:.0f} µs | {1e3 * m:.1f} ms | "
            f"{1e3 * j:.1f} ms | {1e3 * c:.1f} ms | {1e3 * f:.1f} ms |"
        )
    print(f"## one valence of `{args.scheme}`, CPU time (median of {args.repeats}; of 2 at n >= 3000)\n")
    print("\n".join(rows))
    print()
    print("| fitted exponent k of t ~ n^k (n >= 100) | k |")
    print("|---|---:|")
    print(f"| spectrum | {exponent(ns, spectrum_t)} |")
    print(f"| map stage (spectrum given) | {exponent(ns, map_t)} |")
    print(f"| certify (whole) | {exponent(ns, cert_t)} |")
    print(f"| float64 baseline | {exponent(ns, float_t)} |")


if __name__ == "__main__":
    main_bench()
