#!/usr/bin/env python3
"""Cross-check of the interpolation LMI of lpv (lpv/synthesis/interpolation_lmi.h)
with CVXOPT, on problems/interpolation/two_input_oscillator*.json.

Needs numpy and cvxopt (not part of the test suite's dependencies; on Debian:
apt-get install python3-cvxopt). Prints the LMI's optimum t* at the file's
rate bound (0.3 /s) with 9 samples per cell and I/1e4 <= Y_c <= I, which
tests/synthesis/gain_interpolation_test.cc compares with both lpv backends,
and the largest rate at which the margin stays positive (the figures:
docs/guide.md, "Stability-preserving interpolation").

The LMI: nodes rho = 0, 1; Y(rho) = (1 - rho) Y0 + rho Y1,
W = (1 - rho) K0 Y0 + rho K1 Y1; at every sample and rate v = +-nu,
-(A Y + Y A' - Bu W - W' Bu' - v (Y1 - Y0)) >= t I.
"""
import numpy as np
from cvxopt import matrix, solvers

solvers.options["show_progress"] = False


def A(r):
    return np.array([[0.0, 1.0], [-(1.0 + r), 0.0]])


def B(r):
    return np.array([[1.0, 0.0], [0.0, 1.0 + r]])


K = [np.array([[1.0, -2.0], [-1.0, 1.0]]), np.array([[1.0, 1.0], [-2.5, 0.5]])]


def unit(i, j):
    e = np.zeros((2, 2))
    e[i, j] = e[j, i] = 1.0
    return e


BASIS = [unit(0, 0), unit(0, 1), unit(1, 1)]
ZERO, EYE = np.zeros((2, 2)), np.eye(2)


def margin(nu, kappa=1e4, samples=9):
    """max t over the 6 scalars of Y0, Y1 and t (cvxopt minimises -t)."""
    G, h = [], []

    def lmi(constant, coefficients):  # constant + sum x_k F_k >= 0
        G.append(matrix(np.array([-F.flatten() for F in coefficients]).T))
        h.append(matrix(constant))

    for node in range(2):
        F = [BASIS[k % 3] if k // 3 == node else ZERO for k in range(6)] + [ZERO]
        lmi(-EYE / kappa, F)
        lmi(EYE, [-f for f in F])
    for r in np.linspace(0.0, 1.0, samples):
        for v in (-nu, nu):
            F = []
            for k in range(6):
                node, Yk = k // 3, BASIS[k % 3]
                w, dw = (1.0 - r, -1.0) if node == 0 else (r, 1.0)
                closed = A(r) - B(r) @ K[node]
                F.append(-(w * (closed @ Yk + Yk @ closed.T) - v * dw * Yk))
            F.append(-EYE)
            lmi(ZERO, F)
    c = matrix(np.r_[np.zeros(6), -1.0])
    solution = solvers.sdp(c, Gl=matrix(np.r_[np.zeros(6), 1.0]).T, hl=matrix([100.0]), Gs=G, hs=h)
    return solution["x"][6]


if __name__ == "__main__":
    print("t* at |rho'| <= 0.3 /s, 9 samples per cell: %.8f" % margin(0.3))
    lo, hi = 0.3, 2.0
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if margin(mid, samples=21) > 1e-7 else (lo, mid)
    print("largest rate with t* > 0 (21 samples): %.4f /s" % lo)
