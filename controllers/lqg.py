"""LQG and LQ designs on the modal model (Callahan 2019, section 7).

The regulator and estimator act on the modal states [q; q_dot] of the design model, expressed
in "sensor units": q_k scaled by the RMS over the four accelerometers of mode k's shape, so a
modal coordinate reads as the mode's displacement at the wing tips (in) and its rate (in/s).
The thesis's published weights (Q = diag(25000, 25000, 10, 10), R = I) are meaningful only in the
thesis's own state units, which it does not publish; in sensor units they do what the thesis
says they were chosen for (the regulator raises the least-damped pole's damping about 4x).

The measurement weight V is the thesis's accelerometer noise covariance (V^2) turned into
(in/s^2)^2 through the nominal 1 V/g. The thesis tuned its estimator's process-noise weight by
watching the estimation error settle after a step; its value (1e-8 in its units) leaves our
estimator as slow as the open loop, so W is a design parameter here (``PROCESS_NOISE``),
chosen so that the estimator error settles in about the open loop's time to first peak.

Washout s/(s+1) on each measurement and the optional roll-off a/(s+a) on each control are part
of the design plant (W_o P F) and then of the controller (F K_bar W_o).
"""

from __future__ import annotations

import control
import numpy as np

from controllers import DesignError
from rig.statespace import input_filter, output_filter, parts
from controllers.weights import diagonal, rolloff as rolloff_tf, washout
from rig.modal_model import CONTROL_INPUTS, ModalModel
from rig.reference import noise_covariance_v2

IN_S2_PER_G = 386.0886
PROCESS_NOISE = 1e-2  # (in/s)^2-like, in sensor units; see the module docstring


def measurement_noise_in_s2() -> np.ndarray:
    """The thesis's noise covariance (V^2) in (in/s^2)^2 at the nominal 1 V/g."""
    return noise_covariance_v2() * IN_S2_PER_G ** 2


def sensor_scaling(model: ModalModel) -> np.ndarray:
    """(2r,) state scaling to sensor units: RMS of each mode's shape over the accelerometers."""
    s = np.sqrt(np.mean(np.asarray(model.v_out) ** 2, axis=0))
    return np.concatenate([s, s])


def design_plant(model: ModalModel, rolloff_rad_s: float | None) -> control.StateSpace:
    """W_o P F: states [modal (2r); roll-off (2, if any); washout (4)]."""
    P = model.ss(CONTROL_INPUTS)
    if rolloff_rad_s is not None:
        P = input_filter(P, diagonal(rolloff_tf(rolloff_rad_s), len(CONTROL_INPUTS)))
    return output_filter(P, diagonal(washout(), P.noutputs))


def wrap(K_bar, rolloff_rad_s: float | None) -> control.StateSpace:
    """F K_bar W_o: the implemented controller, accelerometers (in/s^2) -> aileron forces (N)."""
    K = input_filter(K_bar, diagonal(washout(), K_bar.ninputs))
    if rolloff_rad_s is not None:
        K = output_filter(K, diagonal(rolloff_tf(rolloff_rad_s), K.noutputs))
    return K


def lqg(model: ModalModel, Q: np.ndarray, R: np.ndarray, *, W: float = PROCESS_NOISE, V: np.ndarray | None = None,
        rolloff_rad_s: float | None = None, name: str = "LQG") -> control.StateSpace:
    """LQG controller (u = K y) for the modal ``model``; Q (2r, 2r) on [q; q_dot] in sensor units, R (2, 2)."""
    r2 = 2 * model.n_modes
    Q, R = np.atleast_2d(Q), np.atleast_2d(R)
    if Q.shape != (r2, r2):
        raise DesignError(f"{name}: Q is {Q.shape}, the {model.n_modes}-mode model has {r2} modal states")
    if R.shape != (2, 2):
        raise DesignError(f"{name}: R is {R.shape}, expected (2, 2) for the aileron pair")
    if np.any(np.linalg.eigvalsh(R) <= 0) or np.any(np.linalg.eigvalsh(0.5 * (Q + Q.T)) < 0):
        raise DesignError(f"{name}: Q must be positive semi-definite and R positive definite")
    if not W > 0:
        raise DesignError(f"{name}: process-noise weight W = {W!r} must be positive")
    V = measurement_noise_in_s2() if V is None else np.atleast_2d(V)
    Pd = design_plant(model, rolloff_rad_s)
    A, B, C, D = parts(Pd)
    n = A.shape[0]
    T = np.diag(sensor_scaling(model))  # x_sensor = T x_modal
    Qf = np.zeros((n, n))
    Qf[:r2, :r2] = T @ Q @ T
    G = np.zeros((n, r2))
    G[:r2] = np.linalg.inv(T)  # process noise W I on the sensor-unit states
    try:
        Kc, _, _ = control.lqr(A, B, Qf, R)
        L, _, _ = control.lqe(A, G, C, W * np.eye(r2), V)
    except Exception as exc:  # slycot / scipy Riccati failures
        raise DesignError(f"{name}: Riccati equation has no stabilising solution ({exc})") from None
    Kc, L = np.asarray(Kc), np.asarray(L)
    # x^' = A x^ + B u + L (y - C x^ - D u), u = -Kc x^
    K_bar = control.ss(A - B @ Kc - L @ C + L @ D @ Kc, L, -Kc, np.zeros((B.shape[1], C.shape[0])))
    return wrap(K_bar, rolloff_rad_s)
