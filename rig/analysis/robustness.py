"""Robustness of a modal controller (Callahan 2019, section 8) and the rig-loop stability check.

Conventions: P (4 x 2) the plant from aileron forces (N) to accelerometers (in/s^2), K (2 x 4)
with u = K y. Output sensitivity S = (I - P K)^-1, complementary sensitivity T = I - S.

- Multiplicative (20 %): robust stability || 0.2 T ||_inf < 1, robust performance
  || |W1 S| + |0.2 T| ||_inf < 1 with W1 = 1 / sup_w ||P|| (largest singular values, added per
  frequency). Reported as the percentage of the 20 % level admitted: 100 / (0.2 sup ||T||) for
  stability; for performance the largest alpha with sup (s(W1 S) + alpha 0.2 s(T)) < 1.
- Modal delta (``rig.analysis.lft``): the sweeps live in ``rig.analysis.sampled_robustness`` (continuous, on the
  design model, and in the rig's sampled loop on its full model); this module holds the loop.
- Structured singular value for Delta = delta I (one repeated real scalar): exact, from the real
  eigenvalues of M(jw), the closed loop seen by the delta channels: mu(w) = max |real lambda|.
  1 / sup mu is the stability margin, which the sweep must reproduce.
- Disk margins (python-control) at the plant input and output.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from rig.analysis.statespace import closed_loop_A, freqresp, is_stable, lower_lft, parts
from rig.analysis import lft
from rig.hardware.actuators import NOMINAL as NOMINAL_ACTUATOR, interval_mean_weight
from rig.hardware.daq import COMPUTE_DELAY_S
from rig.analysis.modal_model import CONTROL_INPUTS, ModalModel

MULTIPLICATIVE_LEVEL = 0.2
DELTA_CAP = 5.0  # sweeps stop at 500 % of a unit delta
AMPLIFIER_BANDWIDTH_HZ = NOMINAL_ACTUATOR["bandwidth_hz"]  # the Copley 412CE current loop (rig.hardware.actuators)
OMEGA = 2 * np.pi * np.logspace(np.log10(0.5), np.log10(60.0), 700)  # rad/s


def sigma_max(H: np.ndarray) -> np.ndarray:
    return np.linalg.svd(H, compute_uv=False)[..., 0]


def sensitivities(P_jw: np.ndarray, K_jw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """S and T (n_w, 4, 4) from P (n_w, 4, 2) and K (n_w, 2, 4), u = K y."""
    I = np.eye(P_jw.shape[1])
    S = np.linalg.inv(I - P_jw @ K_jw)
    return S, I - S


def _complementary_sensitivity(P: control.StateSpace, K: control.StateSpace) -> control.StateSpace:
    """T = I - S, S = (I - P K)^-1 (u = K y), as a state space."""
    I = control.ss([], [], [], np.eye(P.noutputs))
    return I - control.feedback(I, -P * K)


def multiplicative(P: control.StateSpace, K: control.StateSpace, omega=OMEGA, level: float = MULTIPLICATIVE_LEVEL) -> tuple[float, float]:
    """(rs %, rp %) of the 20 % multiplicative uncertainty admitted.

    The suprema of ||T|| and ||P|| are exact (``control.linfnorm``: a 2 % mode's peak falls
    between the points of any practical grid); robust performance is checked on ``omega`` plus
    the two peak frequencies.
    """
    t_peak, t_w = control.linfnorm(_complementary_sensitivity(P, K))
    p_peak, p_w = control.linfnorm(P)
    omega = np.union1d(omega, [w for w in (t_w, p_w) if np.isfinite(w) and w > 0])
    Pj, Kj = freqresp(P, omega), freqresp(K, omega)
    S, T = sensitivities(Pj, Kj)
    sT = sigma_max(T)
    rs = 100.0 / (level * float(t_peak))
    w1S = sigma_max(S) / float(p_peak)
    rp = 0.0 if np.any(w1S >= 1) else 100.0 * float(np.min((1 - w1S) / (level * sT)))
    return float(rs), float(rp)


def delta_loop(model: ModalModel, K: control.StateSpace, U: dict[str, float]) -> control.StateSpace:
    """M: the closed loop from the delta channels' inputs to their outputs (p x p)."""
    G = lft.modal_lft(model, U, inputs=CONTROL_INPUTS)
    p = lft.n_delta(model, U)
    return lower_lft(G, p, p, K)


def mu_repeated_real(model: ModalModel, K: control.StateSpace, U: dict[str, float], omega=OMEGA) -> np.ndarray:
    """mu(w) for Delta = delta I on the grid ``omega``: the largest |lambda| among the eigenvalues
    of M(jw) that are real there (0 where none is).

    A real eigenvalue of a complex M(jw) occurs at isolated frequencies, between grid points:
    eigenvalues are tracked from one frequency to the next and, where one's imaginary part
    changes sign, its real part at the crossing (linear interpolation) is assigned to the nearer
    grid point. At w = 0, M is real and its real eigenvalues count directly.
    """
    omega = np.asarray(omega, dtype=float)
    Mj = freqresp(delta_loop(model, K, U), omega)
    lam = np.linalg.eigvals(Mj)  # (n_w, p)
    mu = np.zeros(len(omega))
    tol = 1e-9
    for i in range(len(omega)):
        real = np.abs(lam[i].imag) <= tol * max(1.0, np.max(np.abs(lam[i])))
        if np.any(real):
            mu[i] = max(mu[i], float(np.max(np.abs(lam[i].real[real]))))
    for i in range(len(omega) - 1):
        a, b = lam[i], lam[i + 1]
        order = np.argmin(np.abs(a[:, None] - b[None, :]), axis=1)  # nearest-neighbour tracking
        for j, k in enumerate(order):
            ya, yb = a[j].imag, b[k].imag
            if ya == 0 or yb == 0 or np.sign(ya) == np.sign(yb):
                continue
            t = ya / (ya - yb)
            x = abs(a[j].real + t * (b[k].real - a[j].real))
            idx = i if t < 0.5 else i + 1
            mu[idx] = max(mu[idx], x)
    return mu


def mu_margin_pct(model: ModalModel, K, U, omega=None) -> float:
    """100 / sup mu, on a grid refined around every closed-loop resonance: the stability margin
    (percent of a unit delta) that the modal sweep must reproduce."""
    A = closed_loop_A(model.ss(CONTROL_INPUTS), K)
    if not is_stable(A):
        return 0.0  # no margin: the nominal loop is already unstable
    ev = np.linalg.eigvals(A)
    w_res = np.abs(ev.imag[(ev.imag > 0) & (np.abs(ev) < 2 * np.pi * 200)])
    grid = OMEGA if omega is None else omega
    dense = np.unique(np.concatenate([[0.0], grid] + [w * np.linspace(0.5, 1.5, 301) for w in w_res]))
    mu = mu_repeated_real(model, K, U, dense)
    peak = float(np.max(mu))
    return float("inf") if peak == 0 else 100.0 / peak


def disk_margins(P: control.StateSpace, K: control.StateSpace, omega=OMEGA) -> dict[str, float]:
    """Balanced disk margins (skew 0) at the plant input (L = -K P) and output (L = -P K)."""
    out = {}
    for where, L in (("input", -K * P), ("output", -P * K)):
        dm, dgm, dpm = control.disk_margins(L, omega)
        out[f"dm_{where}"] = float(dm)
        out[f"dgm_{where}_db"] = float(dgm)  # python-control returns the disk gain margin in dB already
        out[f"dpm_{where}_deg"] = float(dpm)
    return out


def held_input_split(sys, dt: float, tau: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Phi, Gamma_old, Gamma_new) of a plant whose held input changes ``tau`` s into each sample.

    x[k+1] = Phi x[k] + Gamma_old u_old + Gamma_new u_new, with u_old held over [0, tau) and
    u_new over [tau, dt): the zero-order hold behind a computational delay shorter than a sample.
    Computed from the eigen-decomposition of A (a modal plant's is well conditioned; the
    augmented matrix exponential is the fallback), 5-10x faster than two exponentials.
    """
    import scipy.linalg

    A, B, _, _ = parts(sys)
    n, m = A.shape[0], B.shape[1]
    lam, V = np.linalg.eig(A)
    Vi = np.linalg.inv(V)
    if np.abs(V).max() * np.abs(Vi).max() * n < 1e8 and np.all(np.abs(lam) > 1e-12):  # a bound on cond(V)
        VB = Vi @ B

        def hold(t: float) -> tuple[np.ndarray, np.ndarray]:
            Phi = (V * np.exp(lam * t)) @ Vi
            return Phi.real, (V @ (VB * (np.expm1(lam * t) / lam)[:, None])).real

        P1, G1 = hold(tau)
        P2, G2 = hold(dt - tau)
        return P2 @ P1, P2 @ G1, G2
    aug = np.block([[A, B], [np.zeros((m, n + m))]])
    E1 = scipy.linalg.expm(aug * tau)
    E2 = scipy.linalg.expm(aug * (dt - tau))
    Phi2, G2 = E2[:n, :n], E2[:n, n:]
    return Phi2 @ E1[:n, :n], Phi2 @ E1[:n, n:], G2


def amplifier_blend(bandwidth_hz: float, dt: float) -> float:
    """g: the share of the previous sample's current command in a sample's mean coil force.

    The Copley's first-order current loop, as ``rig.hardware.actuators.DriveChain`` models it: the force
    over a sample is the mean of the current's exponential approach, (1 - g) i_ref[k] + g i[k-1],
    g = (1 - exp(-w dt)) / (w dt); at 800 Hz and 2 ms the current settles within the sample
    (exp(-w dt) ~ 4e-5, neglected), so i[k-1] is i_ref[k-1].
    """
    return float(interval_mean_weight(bandwidth_hz, dt))


@dataclass(frozen=True)
class SampledLoop:
    """x[k+1] = A x[k] + Bw w[k] + Bv v[k], y[k] = Cy x[k]: the rig's sampled loop with a force w
    (N, on the aileron pair, held over each sample) added at the plant input, v the measurement
    noise on the four accelerometers as the controller reads them (in/s^2, after the ADXL203
    filter), and y the accelerometers as sampled (in/s^2, before the ADXL203 filter)."""

    A: np.ndarray
    Bw: np.ndarray
    Cy: np.ndarray
    dt: float
    Bv: np.ndarray | None = None


def rig_loop_A(plant: ModalModel, controller, delay_s: float = COMPUTE_DELAY_S, **loop) -> np.ndarray:
    """State matrix of the rig's sampled loop (``rig_loop``). Spectral radius < 1: stable."""
    return rig_loop(plant, controller, delay_s, **loop).A


def delay_split(delay_s: float, dt: float) -> tuple[int, float]:
    """(whole samples, the remaining fraction in s) of a computational delay ``delay_s``."""
    if not (np.isfinite(delay_s) and delay_s >= 0):
        raise ValueError(f"computational delay {delay_s!r} s: must be a finite, non-negative time")
    n_whole = int(np.floor(delay_s / dt + 1e-9))
    return n_whole, max(0.0, delay_s - n_whole * dt)


def held_plant(plant: ModalModel, dt: float, delay_s: float = COMPUTE_DELAY_S) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``held_input_split`` of the plant's control channels for ``rig_loop``: independent of the
    controller, so a caller closing several controllers on one plant computes it once."""
    return held_input_split(plant.ss(CONTROL_INPUTS), dt, delay_split(delay_s, dt)[1])


def rig_loop(plant: ModalModel, controller, delay_s: float = COMPUTE_DELAY_S,
             sensor_bandwidth_hz: float | None = None,
             amplifier_bandwidth_hz: float | None = AMPLIFIER_BANDWIDTH_HZ, held=None) -> SampledLoop:
    """The rig's sampled loop: the plant held between output updates, the ADXL203 output filter,
    the discrete controller, ``delay_s`` of computational delay (whole samples and a fraction:
    each output reaches the amplifiers ``delay_s`` after the inputs it was computed from were
    sampled) and the amplifiers' current loop (``None``: left out).

    ``controller`` is a ``rig.experiment.DiscreteController``; ``held``: ``held_plant(plant,
    controller.dt, delay_s)`` when the caller has it.
    """
    from rig.hardware.accelerometers import BANDWIDTH_HZ

    dt = controller.dt
    n_whole, tau = delay_split(delay_s, dt)
    g = 0.0 if amplifier_bandwidth_hz is None else amplifier_blend(amplifier_bandwidth_hz, dt)
    P = plant.ss(CONTROL_INPUTS)
    Ad, G_old, G_new = held_input_split(P, dt, tau) if held is None else held
    _, _, C, D = parts(P)
    a = np.exp(-2 * np.pi * (BANDWIDTH_HZ if sensor_bandwidth_hz is None else sensor_bandwidth_hz) * dt)
    Ak, Bk, Ck, Dk = controller.A, controller.B, controller.C, controller.D
    nx, nk, ny, nu = Ad.shape[0], Ak.shape[0], C.shape[0], G_new.shape[1]
    oldest = n_whole + 1 + (g > 0)  # commands c[k-oldest] .. c[k-1] are kept
    n = nx + ny + nk + nu * oldest
    ix, isx, ik = slice(0, nx), slice(nx, nx + ny), slice(nx + ny, nx + ny + nk)
    iq = {j: slice(nx + ny + nk + nu * (oldest - j), nx + ny + nk + nu * (oldest - j + 1)) for j in range(1, oldest + 1)}
    # s[k] = a s_prev + (1 - a)(C x + D f), f the force held as the sample is taken
    s_row = np.zeros((ny, n))
    c_row = np.zeros((nu, n))

    def command(j: int) -> np.ndarray:
        """c[k-j] as rows over the loop state (c[k] itself: c_row, complete once s_row is)."""
        if j == 0:
            return c_row
        out = np.zeros((nu, n))
        out[:, iq[j]] = np.eye(nu)
        return out

    def force(j: int) -> np.ndarray:
        """The mean coil force of the command c[k-j]'s sample: (1 - g) c[k-j] + g c[k-j-1]."""
        return (1 - g) * command(j) + (g * command(j + 1) if g > 0 else 0.0)

    f_old = force(n_whole + 1)  # held over [0, tau) of the sample; queue entries only
    s_row[:, ix], s_row[:, isx] = (1 - a) * C, a * np.eye(ny)
    s_row += (1 - a) * D @ f_old
    c_row[:] = Dk @ s_row  # c[k] = Ck xk + Dk s[k]
    c_row[:, ik] += Ck
    M = np.zeros((n, n))
    M[ix] = G_old @ f_old + G_new @ force(n_whole)
    M[ix, ix] += Ad
    M[isx] = s_row
    M[ik] = Bk @ s_row
    M[ik, ik] += Ak
    for j in range(2, oldest + 1):
        M[iq[j]] = command(j - 1)
    M[iq[1]] = c_row
    Bw = np.zeros((n, nu))
    Bw[ix] = G_old + G_new
    Cy = np.zeros((ny, n))
    Cy[:, ix] = C
    Cy += D @ f_old
    # The noise enters where the controller reads s[k] (not the filter's own state): through
    # Bk, through c[k] = ... + Dk (s[k] + v) into the queue, and into the plant within the
    # sample when the command acts before the next one (no whole sample of delay).
    Bv = np.zeros((n, ny))
    Bv[ik] = Bk
    Bv[iq[1]] = Dk
    if n_whole == 0:
        Bv[ix] = (1 - g) * G_new @ Dk
    return SampledLoop(M, Bw, Cy, dt, Bv)


def rig_loop_stable(plant: ModalModel, controller, delay_s: float = COMPUTE_DELAY_S, **loop) -> tuple[bool, float]:
    """(stable, spectral radius) of the rig's sampled loop (``loop``: rig_loop_A's other options)."""
    rho, _ = rig_loop_worst(plant, controller, delay_s, **loop)
    return rho < 1.0, rho


def rig_loop_worst(plant: ModalModel, controller, delay_s: float = COMPUTE_DELAY_S, **loop) -> tuple[float, float]:
    """(spectral radius, frequency in Hz of that eigenvalue) of the rig's sampled loop."""
    return largest_pole(np.linalg.eigvals(rig_loop_A(plant, controller, delay_s, **loop)), controller.dt)


def largest_pole(z: np.ndarray, dt: float) -> tuple[float, float]:
    """(spectral radius, frequency in Hz) of the largest of a discrete loop's eigenvalues ``z``."""
    i = int(np.argmax(np.abs(z)))
    return float(np.abs(z[i])), float(abs(np.angle(z[i])) / (2 * np.pi * dt))


def fitted_delta(freqs_hz: np.ndarray, nominal_hz: np.ndarray, U: np.ndarray) -> float:
    """The delta that best explains a configuration's frequencies: least squares of f/f0 - 1 = U delta."""
    U = np.asarray(U, dtype=float)
    return float(U @ (np.asarray(freqs_hz) / np.asarray(nominal_hz) - 1) / (U @ U))
