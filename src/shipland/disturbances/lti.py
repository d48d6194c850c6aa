"""Minimal SISO LTI tools for the turbulence filters, without importing ``scipy.signal``.

``scipy.signal`` costs about a second at import (it pulls in scipy.stats); the four
operations the shaping filters need are small, so they are written here with the same
arithmetic as scipy 1.x (controllable canonical form, ZOH by the matrix exponential of
the augmented system, ``poly``-based ss2tf, transposed direct form II filtering), which
the tests check against ``scipy.signal`` itself.
"""

import numba

from shipland.core.jit import KERNEL
import numpy as np


def tf2ss(num, den):
    """Controllable canonical realisation (A, B, C, D) of num(s)/den(s) (as scipy.signal.tf2ss)."""
    den = np.trim_zeros(np.atleast_1d(np.asarray(den, dtype=float)), "f")
    num = np.atleast_1d(np.asarray(num, dtype=float)) / den[0]
    den = den / den[0]
    num = np.trim_zeros(num, "f") if np.any(num) else num[-1:]
    K = len(den)
    if len(num) > K:
        raise ValueError("improper transfer function: num is longer than den")
    num = np.concatenate([np.zeros(K - len(num)), num])[None, :]
    if K == 1:
        return np.zeros((1, 1)), np.zeros((1, 1)), np.zeros((1, 1)), num.reshape(1, 1)
    A = np.r_[-np.array([den[1:]]), np.eye(K - 2, K - 1)]
    B = np.eye(K - 1, 1)
    C = num[:, 1:] - np.outer(num[:, 0], den[1:])
    D = num[:, :1].copy()
    return A, B, C, D


def c2d_zoh(A, B, C, D, h):
    """Exact zero-order-hold discretisation: expm of [[A, B], [0, 0]] h (as scipy.signal.cont2discrete)."""
    import scipy.linalg

    n, m = A.shape[0], B.shape[1]
    em = np.vstack((np.hstack((A, B)), np.zeros((m, n + m))))
    ms = scipy.linalg.expm(h * em)[:n, :]
    return ms[:, :n], ms[:, n:], C, D


def ss2tf(A, B, C, D):
    """Transfer function (num, den) of a SISO state-space system (as scipy.signal.ss2tf)."""
    den = np.poly(A)
    num = np.poly(A - np.dot(B, np.atleast_2d(C[0, :]))) + (D[0, 0] - 1) * den
    return num, den


def lfilter_tdf2(b, a, x, zi):
    """y = filter(b, a, x) with initial state zi, transposed direct form II, a[0] == 1
    (the recursion of scipy.signal.lfilter): :func:`lfilter_columns` with one column."""
    n = len(b)
    y = np.empty((len(x), 1))
    lfilter_columns(
        np.reshape(b, (1, n)),
        np.reshape(a, (1, n)),
        np.array([n]),
        np.reshape(x, (-1, 1)),
        np.reshape(zi, (1, n - 1)),
        np.ones(1),
        np.ones(1),
        y,
    )
    return y[:, 0]


@numba.njit(**KERNEL)
def lfilter_columns(b, a, n, x, zi, gain_in, gain_out, y):
    """y[:, c] = gain_out[c] filter(b[c], a[c], gain_in[c] x[:, c]) for each column c of
    x (time-major, as drawn): the recursion of scipy.signal.lfilter (transposed direct form
    II, a[c, 0] == 1) of order n[c] - 1, from the initial state zi[c, :n[c] - 1]; rows
    b[c], a[c] hold n[c] coefficients (the rest unused). The same operations, in the same
    order, as scipy's filter of each column on its own (a gain of 1.0 is exact). Orders 2
    and 3 (the turbulence forms) keep the state in locals (4x as fast as in memory)."""
    for c in range(x.shape[1]):
        m, gi, go = n[c], gain_in[c], gain_out[c]
        if m == 3:
            b0, b1, b2, a1, a2 = b[c, 0], b[c, 1], b[c, 2], a[c, 1], a[c, 2]
            z0, z1 = zi[c, 0], zi[c, 1]
            for k in range(x.shape[0]):
                xk = gi * x[k, c]
                yk = z0 + b0 * xk
                z0 = z1 + xk * b1 - yk * a1
                z1 = xk * b2 - yk * a2
                y[k, c] = go * yk
        elif m == 4:
            b0, b1, b2, b3, a1, a2, a3 = b[c, 0], b[c, 1], b[c, 2], b[c, 3], a[c, 1], a[c, 2], a[c, 3]
            z0, z1, z2 = zi[c, 0], zi[c, 1], zi[c, 2]
            for k in range(x.shape[0]):
                xk = gi * x[k, c]
                yk = z0 + b0 * xk
                z0 = z1 + xk * b1 - yk * a1
                z1 = z2 + xk * b2 - yk * a2
                z2 = xk * b3 - yk * a3
                y[k, c] = go * yk
        else:  # any order: the state in memory
            z = zi[c, : m - 1].copy()
            for k in range(x.shape[0]):
                xk = gi * x[k, c]
                yk = z[0] + b[c, 0] * xk
                for i in range(m - 2):
                    z[i] = z[i + 1] + xk * b[c, i + 1] - yk * a[c, i + 1]
                z[m - 2] = xk * b[c, m - 1] - yk * a[c, m - 1]
                y[k, c] = go * yk
