"""The coefficients of the f32 arc cosine kernel (codegen/src/kernels_f32.rs).

acos x = sqrt(1 - x) g(x) on [0, 1], with g analytic there (its nearest singularity is the
branch point at x = -1). P is the polynomial of degree 9 that interpolates g at the Chebyshev
nodes of [0, 1], written in the monomial basis of x with exact rational arithmetic and then
rounded to f64. The script prints P's coefficients and its largest relative error |P/g - 1|
on a grid of 200,001 points (about 3.9e-10, 2^-31.3); the exhaustive test of the kernel
(`cargo test --release -p quatspec-codegen --test kernels -- --ignored`) is what bounds the
kernel itself. Standard library only: `python3 codegen/tools/fit_acos.py`.
"""

import math
from fractions import Fraction

DEGREE = 9


def g(x):
    return math.sqrt(2.0) if x == 1.0 else math.acos(x) / math.sqrt(1.0 - x)


def chebyshev_coefficients(n):
    """c_j with g(x) ~ sum c_j T_j(2x - 1), interpolating at the n + 1 Chebyshev nodes."""
    m = n + 1
    f = [g(0.5 + 0.5 * math.cos(math.pi * (k + 0.5) / m)) for k in range(m)]
    c = [
        2.0 / m * sum(f[k] * math.cos(math.pi * j * (k + 0.5) / m) for k in range(m))
        for j in range(m)
    ]
    c[0] /= 2
    return c


def monomial(c):
    """The coefficients in x of sum c_j T_j(2x - 1), exactly, then rounded to f64."""
    t = [[Fraction(1)], [Fraction(-1), Fraction(2)]]
    for j in range(2, len(c)):
        new = [Fraction(0)] * (j + 1)
        for i, v in enumerate(t[j - 1]):
            new[i] -= 2 * v
            new[i + 1] += 4 * v
        for i, v in enumerate(t[j - 2]):
            new[i] -= v
        t.append(new)
    out = [Fraction(0)] * len(c)
    for j, cj in enumerate(c):
        for i, v in enumerate(t[j]):
            out[i] += Fraction(cj) * v
    return [float(v) for v in out]


def main():
    p = monomial(chebyshev_coefficients(DEGREE))
    worst = 0.0
    for k in range(200001):
        x = k / 200000
        y = 0.0
        for c in reversed(p):
            y = y * x + c
        worst = max(worst, abs(y / g(x) - 1))
    for i, c in enumerate(p):
        print(f"    const C{i}: f64 = {c!r};")
    print(f"// max |P/g - 1| on the grid: {worst:.3e} (2^{math.log2(worst):.1f})")


if __name__ == "__main__":
    main()
