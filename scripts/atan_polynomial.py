"""Coefficients of the polynomial P with atan(x) = x P(x^2) for |x| <= tan(pi/8), used by
crates/physics/src/aero/angles.rs (ATAN): the Chebyshev interpolant of atan(x)/x in z = x^2 on
[0, tan(pi/8)^2], computed in 50-digit decimal arithmetic, turned into powers of z and rounded to
doubles. Prints the coefficients and the largest error of the rounded polynomial, evaluated in
doubles by Horner, relative to atan, on a fine grid.

    python3 scripts/atan_polynomial.py [DEGREE]
"""
import math
import sys
from decimal import Decimal as D, getcontext

getcontext().prec = 50
degree = int(sys.argv[1]) if len(sys.argv) > 1 else 11


def atan_over_x(z):
    """atan(x)/x = sum (-z)^n / (2n + 1), z = x^2 < 0.2."""
    total, term, n = D(0), D(1), 0
    while abs(term) > D(10) ** -48:
        total += term / (2 * n + 1)
        term *= -z
        n += 1
    return total


pi = D("3.14159265358979323846264338327950288419716939937510")
tan_pi_8 = D(2).sqrt() - 1
zmax = tan_pi_8 * tan_pi_8
n = degree + 1


def cos_d(x):
    """cos in decimals, by its series."""
    total, term, k = D(0), D(1), 0
    while abs(term) > D(10) ** -48:
        total += term
        term *= -x * x / ((2 * k + 1) * (2 * k + 2))
        k += 1
    return total


# Chebyshev nodes on [-1, 1] -> z in [0, zmax]
nodes = [cos_d(pi * (2 * k + 1) / (2 * n)) for k in range(n)]
values = [atan_over_x((t + 1) / 2 * zmax) for t in nodes]
cheb = []
for j in range(n):
    s = sum(v * cos_d(pi * j * (2 * k + 1) / (2 * n)) for k, v in enumerate(values))
    cheb.append(s * 2 / n)
cheb[0] /= 2
# sum c_j T_j(t), t = 2 z / zmax - 1, into powers of z: T_j by recurrence as polynomials in t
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
# t = a z + b with a = 2/zmax, b = -1: expand sum in_t[i] (a z + b)^i
a, b = 2 / zmax, D(-1)
in_z = [D(0)] * n
for i, c in enumerate(in_t):
    # binomial expansion
    for k in range(i + 1):
        in_z[k] += c * math.comb(i, k) * a ** k * b ** (i - k)
coefficients = [float(c) for c in in_z]
worst = 0.0
for i in range(20001):
    x = float(tan_pi_8) * i / 20000
    z = x * x
    p = 0.0
    for c in reversed(coefficients):
        p = p * z + c
    exact = float(D(x) * atan_over_x(D(x) * D(x)))
    if exact:
        worst = max(worst, abs(x * p - exact) / exact)
for c in coefficients:
    print(repr(c))
print(f"degree {degree} in z: largest relative error {worst:.2e}", file=sys.stderr)
