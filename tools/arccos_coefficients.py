#!/usr/bin/env python3
"""Coefficients of the vector arc cosine in src/traits/kernels.rs.

asin(t) = t + t z P(z), z = t^2, t in [0, 1/2], so P(z) = (asin(sqrt z)/sqrt z - 1)/z
= (2F1(1/2, 1/2; 3/2; z) - 1)/z over z in [0, 1/4]. P is fitted by a Remez exchange
(minimax) in 100-digit arithmetic, weighted by the error it makes in asin(t) itself:
asin(t) (1 + e), e = z (p(z) - P(z)) / (1 + z P(z)). The coefficients are then rounded to
f64 (nearest) and the rounded polynomial's weighted error is printed.

Usage: python3 tools/arccos_coefficients.py [DEGREE]   (needs mpmath: pip install mpmath)
Prints the Rust constant, and the weighted error of the exact and of the rounded fit.
"""
import sys

import mpmath as mp

mp.mp.dps = 100
A, B = mp.mpf(0), mp.mpf(1) / 4


def target(z):
    """P(z) = (asin(sqrt z)/sqrt z - 1)/z, 1/6 at z = 0."""
    if z == 0:
        return mp.mpf(1) / 6
    return (mp.hyp2f1(0.5, 0.5, 1.5, z) - 1) / z


def weight(z):
    """The factor from an error in P to the relative error of asin(t)."""
    return z / (1 + z * target(z))


def horner(c, z):
    s = mp.mpf(0)
    for a in reversed(c):
        s = s * z + a
    return s


def error(c, z):
    return (horner(c, z) - target(z)) * weight(z)


def remez(n, iterations=30):
    """Minimax p of degree n for the weighted error over [A, B]."""
    m = n + 2
    # Reference: Chebyshev extrema over (A, B], the weight vanishes at A.
    ref = [A + (B - A) * (1 - mp.cos(mp.pi * (i + 1) / m)) / 2 for i in range(m)]
    grid = [A + (B - A) * mp.mpf(i) / 4000 for i in range(1, 4001)]
    for _ in range(iterations):
        # Solve sum c_j z_i^j - (-1)^i E / w(z_i) = P(z_i).
        M = mp.matrix(m, m)
        rhs = mp.matrix(m, 1)
        for i, z in enumerate(ref):
            for j in range(n + 1):
                M[i, j] = z**j
            M[i, n + 1] = (-1) ** i / weight(z)
            rhs[i] = target(z)
        sol = mp.lu_solve(M, rhs)
        c = [sol[j] for j in range(n + 1)]
        # New reference: the extremum of each sign run of the error on the grid.
        e = [error(c, z) for z in grid]
        runs, cur = [], [0]
        for i in range(1, len(grid)):
            if mp.sign(e[i]) == mp.sign(e[cur[-1]]):
                cur.append(i)
            else:
                runs.append(cur)
                cur = [i]
        runs.append(cur)
        peaks = [max(r, key=lambda i: abs(e[i])) for r in runs]
        while len(peaks) > m:  # drop the smaller end
            if abs(e[peaks[0]]) < abs(e[peaks[-1]]):
                peaks.pop(0)
            else:
                peaks.pop()
        if len(peaks) < m:
            break
        ref = [grid[i] for i in peaks]
    worst = max(abs(x) for x in e)
    return c, worst


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 11
    c, worst = remez(n)
    rounded = [float(a) for a in c]
    grid = [B * mp.mpf(i) / 20000 for i in range(1, 20001)]
    worst_rounded = max(abs(error([mp.mpf(a) for a in rounded], z)) for z in grid)
    eps = mp.mpf(2) ** -53
    print(f"// degree {n}: weighted error {mp.nstr(worst, 3)} ({mp.nstr(worst / eps, 3)} half-ulp),"
          f" rounded to f64 {mp.nstr(worst_rounded, 3)} ({mp.nstr(worst_rounded / eps, 3)} half-ulp)")
    print(f"const ASIN_POLY: [f64; {n + 1}] = [")
    for a in rounded:
        print(f"    {a!r},")
    print("];")


if __name__ == "__main__":
    main()
