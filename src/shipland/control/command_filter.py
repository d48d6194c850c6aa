"""Second-order command filter (10) for the desired attitude (REVIEW §2.8).

X1_dot = X2,  X2_dot = -2 Lambda omega_n X2 - omega_n^2 (X1 - eta_d); outputs
hat eta_dot_1d = X2 and hat eta_ddot_1d = X2_dot (used in F2). omega_n is the natural
frequency ("damping frequency" in the paper). Initialise X1 = eta_1d(0), X2 = 0.
"""

import numba


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def command_filter_step(X1, X2, eta_d, omega_n, Lambda, h, X1_out, X2_out, X2_dot_out):
    """One explicit Euler step of (10) on 3-vectors; outputs may alias the inputs.

    X2_dot_out receives the derivative X2_dot at the old state (hat eta_ddot_1d).
    """
    w2 = omega_n * omega_n
    two_zw = 2.0 * Lambda * omega_n
    for i in range(3):
        x1 = X1[i]
        x2 = X2[i]
        x2_dot = -two_zw * x2 - w2 * (x1 - eta_d[i])  # Eq. (10)
        X1_out[i] = x1 + h * x2  # Eq. (10): X1_dot = X2
        X2_out[i] = x2 + h * x2_dot
        X2_dot_out[i] = x2_dot
