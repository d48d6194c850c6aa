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


@numba.njit(**KERNEL)
def lfilter_tdf2(b, a, x, zi):
    """y = filter(b, a, x) with initial state zi, transposed direct form II, a[0] == 1
    (the recursion of scipy.signal.lfilter)."""
    n = b.shape[0]
    z = zi.copy()
    y = np.empty(x.shape[0])
    for k in range(x.shape[0]):
        xk = x[k]
        yk = z[0] + b[0] * xk
        for i in range(n - 2):
            z[i] = z[i + 1] + xk * b[i + 1] - yk * a[i + 1]
        z[n - 2] = xk * b[n - 1] - yk * a[n - 1]
        y[k] = yk
    return y
