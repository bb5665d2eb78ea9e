"""Coefficients of the polynomials of crates/physics/src/angles.rs: each the Chebyshev
interpolant, in z = x^2, of
    ATAN: atan(x)/x for |x| <= tan(pi/8),
    COS:  cos(y) for |y| <= 1.9,
    SIN:  sin(y)/y for |y| <= 1.9,
computed in 50-digit decimal arithmetic, turned into powers of z and rounded to doubles. Prints
each set of coefficients and the largest error of the rounded polynomial (evaluated in doubles
by Horner's rule) on a fine grid: relative for atan, absolute for sin and cos.

    python3 scripts/atan_polynomial.py
"""
import math
import sys
from decimal import Decimal as D, getcontext

getcontext().prec = 50
EPS = D(10) ** -48
pi = D("3.14159265358979323846264338327950288419716939937510")


def series(z, term_ratio, first=D(1)):
    """sum of terms t_0 = first, t_{n+1} = t_n * term_ratio(n, z)."""
    total, term, n = D(0), first, 0
    while abs(term) > EPS:
        total += term
        term *= term_ratio(n, z)
        n += 1
    return total


def atan_over_x(z):
    return series(z, lambda n, z: -z * (2 * n + 1) / (2 * n + 3))


def cos_sqrt(z):
    return series(z, lambda n, z: -z / ((2 * n + 1) * (2 * n + 2)))


def sin_sqrt_over_sqrt(z):
    return series(z, lambda n, z: -z / ((2 * n + 2) * (2 * n + 3)))


def cos_d(x):
    return cos_sqrt(x * x)


def fit(f, zmax, degree):
    n = degree + 1
    nodes = [cos_d(pi * (2 * k + 1) / (2 * n)) for k in range(n)]
    values = [f((t + 1) / 2 * zmax) for t in nodes]
    cheb = [sum(v * cos_d(pi * j * (2 * k + 1) / (2 * n)) for k, v in enumerate(values)) * 2 / n
            for j in range(n)]
    cheb[0] /= 2
    t_polys = [[D(1)], [D(0), D(1)]]
    while len(t_polys) < n:
        a, b = t_polys[-1], t_polys[-2]
        nxt = [D(0)] + [2 * c for c in a]
        for i, c in enumerate(b):
            nxt[i] -= c
        t_polys.append(nxt)
    in_t = [D(0)] * n
    for c, p in zip(cheb, t_polys):
        for i, pc in enumerate(p):
            in_t[i] += c * pc
    a, b = 2 / zmax, D(-1)
    in_z = [D(0)] * n
    for i, c in enumerate(in_t):
        for k in range(i + 1):
            in_z[k] += c * math.comb(i, k) * a ** k * b ** (i - k)
    return [float(c) for c in in_z]


def horner(z, coefficients):
    p = 0.0
    for c in reversed(coefficients):
        p = p * z + c
    return p


tan_pi_8 = D(2).sqrt() - 1
cases = [
    ("ATAN", atan_over_x, tan_pi_8, 10, True),
    ("COS", cos_sqrt, D("1.9"), int(sys.argv[1]) if len(sys.argv) > 1 else 8, False),
    ("SIN", sin_sqrt_over_sqrt, D("1.9"), int(sys.argv[1]) if len(sys.argv) > 1 else 8, False),
]
for name, f, xmax, degree, relative in cases:
    coefficients = fit(f, xmax * xmax, degree)
    worst = 0.0
    for i in range(1, 20001):
        x = float(xmax) * i / 20000
        exact = D(x) * f(D(x) * D(x)) if name != "COS" else f(D(x) * D(x))
        got = horner(x * x, coefficients) * (1.0 if name == "COS" else x)
        error = abs(D(got) - exact)
        worst = max(worst, float(error / abs(exact) if relative else error))
    print(f"{name} (degree {degree} in x^2, largest error {worst:.1e}):")
    print(",\n".join(repr(c) for c in coefficients))
