"""Active flutter suppression: the aileron stingers against the aeroelastic instability.

The design model is the p-method's own state space (``rig.aero.rfa``: the retained modes with
Roger's lag states at the set airspeed) with the two aileron stingers' forces as inputs and the
four accelerometers' wing-normal accelerations (in/s^2) as outputs, put in the DAQ loop's
discrete time as the rig runs it:

- as ``rig.analysis.robustness.rig_loop`` models the rig's loop (the closed-loop check uses it):
  a zero-order hold over the 2 ms sample on the forces, the command computed from the sample at
  t_k acting from t_k + 0.25 ms (the computational delay), the amplifiers' current loop (800 Hz)
  blending the previous command into each sample's force, the ADXL203's 50 Hz output filter per
  sample; the previous two commands are plant states, and the accelerometers see the force held
  as they are sampled (on the rig, modelling the delay turned a growing response at 39 m/s into
  a decaying one: the accelerometers' mass-line feedthrough makes the loop sensitive to it);
- a digital roll-off on the four accelerometer channels (second-order Butterworth at
  ``rolloff_hz``, 3 Hz: below every configuration's first elastic mode, 4.5-5.3 Hz), part of the
  controller: the instability is the suspension pendulum at about 0.7 Hz, the sandbags move the
  elastic modes above it by several per cent, and a model-based estimator that puts gain on
  mismatched, 2 %-damped elastic modes destabilises them (spillover: without the roll-off the
  configuration 0 design left 20-30 Hz modes unstable in configurations 3 and 6).

``lqg`` is the LQG on that model (FS-LQG). Weights by Bryson's rule on the rig's limits, not on
the outcome: the state cost is the four stinger attachments' vertical displacement over the
armature's half stroke (6.35 mm), the control cost the aileron force over the calibrated range's
top (4.75 N at 5 V). The Kalman filter's process noise is a 0.75 N force error on every stinger
(the 1 V gust burst's force, unknown to the controller), its measurement noise the thesis's
accelerometer covariance. The design airspeed is the test's (``scheduled``: the law is redesigned at
each tunnel speed, gain scheduling on dynamic pressure as flight flutter-suppression systems do).

``hinf`` is the H-infinity design: discrete H-infinity on the same plant and weights with the
thesis's modal-delta channel added (each uncertain mode's stiffness w_k^2 (1 + 2 U_k delta)). Its U
(``design_U``: ``[uncertainty] fs_hinf_design_U``, by default ``twin``: the measured U on the six
table modes and the twin's fit on the six suspension modes) includes the bags' effect on the
pendulum modes. ``FS-Hinf-nominal`` is it on the nominal configuration's model (the earlier
FS-Hinf: its small-gain guarantee covers only |delta| below about 1 / gamma); ``FS-Hinf``, the
robust design, is it on the family's worst member, offered only where its loop is stable over
the whole family (``rig.aero.robust_suppression``).
``FS-LQG-nominal`` is FS-LQG on the nominal configuration, the comparison without the delta.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.linalg as sla

from rig.aero import emulation
from rig.hardware.daq import COMPUTE_DELAY_S
from rig.model.article import STINGERS

AILERONS = (STINGERS.index("aileron_left"), STINGERS.index("aileron_right"))
DT = 1 / 500.0
HALF_STROKE_M = 0.0127 / 2  # [stinger] stroke: the armature rests mid-stroke
FORCE_RANGE_N = 4.75  # 1 N/V above the 0.25 V deadzone at 5 V (rig.hardware.actuators)
FORCE_ERROR_N = 0.75  # the wind tunnel's 1 V gust burst through 1 N/V less the deadzone
ROLLOFF_HZ = 3.0
GAMMA_MAX = 1e7  # the synthesis searches gamma up to this; no admissible controller below it is a design limit


def design_U(parameters=None, configurations=None) -> dict[str, float]:
    """FS-Hinf's design uncertainty {mode name: U}: ``rig.analysis.mode_uncertainty.flutter_table``
    under ``[uncertainty] fs_hinf_design_U`` of the ``parameters`` file (a frequency U rule), on the
    survey of the ``configurations`` file (None: the model's),
    computed once per process for the files' contents (a campaign's tasks carry them as text)."""
    from rig.analysis import mode_uncertainty as mu

    key = tuple(None if f is None else Path(f).read_text() for f in (parameters, configurations))
    if key not in _DESIGN_U:
        _DESIGN_U[key] = mu.flutter_U(mu.flutter_table(mu.survey(parameters, configurations), mu.flutter_rule(parameters, "fs_hinf_design_U", mu.U_RULES)))
    return dict(_DESIGN_U[key])


_DESIGN_U: dict = {}


class DesignLimitError(ValueError):
    """A suppression law has no admissible design at the asked speed (the plant's limit, not a fault)."""


@dataclass(frozen=True)
class SampledPlant:
    """The aeroelastic model at one airspeed as the loop samples it, states
    z_k = [x_k (the p-method's), s_{k-1} (4,), c_{k-1} (nu,), c_{k-2} (nu,)]: z+ = A z + B c,
    s_k = C z (the accelerometers after the ADXL203 output filter, in/s^2), c the commanded
    stingers' forces (N; nu = 2, the aileron pair, unless ``sampled_plant``'s ``inputs`` say
    otherwise); ``Bw`` (n, 4): every stinger's force, held over the sample, as a disturbance (N);
    ``Cz`` (4, n): the stinger attachments' vertical displacement (m)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    Bw: np.ndarray
    Cz: np.ndarray
    speed: float


class _Plant:
    """The aeroelastic state space in the face ``rig.analysis.robustness.rig_loop`` reads."""

    def __init__(self, ss):
        self._ss = ss

    def ss(self, inputs=None):
        return self._ss


def aeroelastic_ss(em: emulation.EmulationModel, speed: float, density: float, stingers=AILERONS):
    """Continuous state space of the configuration's aeroelastic model (``em.tm``: basis and
    Roger fit) at ``speed`` (m/s): inputs the ``stingers``' forces (N, at the attachments),
    outputs the four accelerometers' wing-normal acceleration (in/s^2), states the p-method's."""
    import control

    tm = em.tm
    basis, rfa = tm.basis, tm.rfa
    m = basis.m
    A = rfa.state_matrix(basis, density, speed)
    q, r = 0.5 * density * speed ** 2, rfa.b_ref / speed
    Minv = np.linalg.inv(basis.M - q * r * r * rfa.A[2])
    Bh = em.Bh[:, list(stingers)]
    B = np.zeros((A.shape[0], Bh.shape[1]))
    B[m:2 * m] = Minv @ Bh
    JP = em.Jy @ basis.shapes
    return control.ss(A, B, JP @ A[m:2 * m], JP @ Minv @ Bh)


def sampled_plant(em: emulation.EmulationModel, speed: float, density: float, dt: float = DT,
                  delay_s: float = COMPUTE_DELAY_S, inputs=AILERONS) -> SampledPlant:
    """The design model at ``speed`` (m/s), sampled as ``rig.analysis.robustness.rig_loop`` models
    the rig's loop: the command computed at t_k reaches the amplifiers ``delay_s`` later (shorter
    than a sample), their current loop blends the previous command into each sample's mean force,
    the ADXL203's output filter acts per sample on the acceleration at the sampling instant.
    ``inputs``: the stingers (``STINGERS`` indices) commanded so, default the aileron pair; all
    four for a replay of a rig record whose gust forces go out the same way (the DAQ's volts are
    delayed and held as the law's are), their mass-line feedthrough into the accelerometers kept
    (``Bw`` has none: a disturbance it carries does not reach the accelerometers directly)."""
    from rig.analysis.robustness import AMPLIFIER_BANDWIDTH_HZ, amplifier_blend, held_input_split
    from rig.hardware.accelerometers import BANDWIDTH_HZ

    if not (0 <= delay_s < dt):
        raise ValueError(f"command delay {delay_s!r} s: the design model needs 0 <= delay < one sample ({dt} s)")
    if not inputs or len(set(inputs)) != len(inputs) or not set(inputs) <= set(range(len(STINGERS))):
        raise ValueError(f"sampled plant inputs {inputs!r}: expected distinct stinger indices 0-{len(STINGERS) - 1}")
    P = aeroelastic_ss(em, speed, density, stingers=range(len(STINGERS)))
    Ad, G_old, G_new = held_input_split(P, dt, delay_s)
    C, D = np.asarray(P.C), np.asarray(P.D)
    a = math.exp(-2 * math.pi * BANDWIDTH_HZ * dt)
    g = amplifier_blend(AMPLIFIER_BANDWIDTH_HZ, dt)
    ail, ny = list(inputs), C.shape[0]
    nx, nu = Ad.shape[0], len(ail)
    ix, isx = slice(0, nx), slice(nx, nx + ny)
    ic1, ic2 = slice(nx + ny, nx + ny + nu), slice(nx + ny + nu, nx + ny + 2 * nu)
    n = nx + ny + 2 * nu
    A, B = np.zeros((n, n)), np.zeros((n, nu))
    # Over [0, delay) the force of c_{k-1} (blended with c_{k-2}), over [delay, dt) that of c_k (with c_{k-1}).
    A[ix, ix] = Ad
    A[ix, ic1] = (1 - g) * G_old[:, ail] + g * G_new[:, ail]
    A[ix, ic2] = g * G_old[:, ail]
    B[ix] = (1 - g) * G_new[:, ail]
    # s_k = a s_{k-1} + (1 - a)(C x_k + D f), f the force held as the sample is taken.
    Cs = np.zeros((ny, n))
    Cs[:, ix], Cs[:, isx] = (1 - a) * C, a * np.eye(ny)
    Cs[:, ic1], Cs[:, ic2] = (1 - a) * (1 - g) * D[:, ail], (1 - a) * g * D[:, ail]
    A[isx] = Cs
    B[ic1] = np.eye(nu)
    A[ic2, ic1] = np.eye(nu)
    Bw = np.zeros((n, len(STINGERS)))
    Bw[ix] = G_old + G_new
    Cz = np.zeros((len(STINGERS), n))
    Cz[:, :em.tm.basis.m] = em.Bh.T
    return SampledPlant(A, B, Cs, Bw, Cz, float(speed))


def _zoh(A: np.ndarray, B: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    n, k = B.shape
    big = sla.expm(np.block([[A, B], [np.zeros((k, n + k))]]) * dt)
    return big[:n, :n], big[:n, n:]


def rolloff(corner_hz: float, channels: int = 4, dt: float = DT) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, C) of the digital roll-off: a second-order Butterworth low-pass per channel, ZOH-discretised."""
    w = 2 * math.pi * corner_hz
    a = np.array([[0.0, 1.0], [-w * w, -math.sqrt(2) * w]])
    b = np.array([[0.0], [w * w]])
    Ad, Bd = _zoh(np.kron(np.eye(channels), a), np.kron(np.eye(channels), b), dt)
    return Ad, Bd, np.kron(np.eye(channels), np.array([[1.0, 0.0]]))


@dataclass(frozen=True)
class DesignPlant:
    """The sampled plant behind the roll-off: states [z (``SampledPlant``), the roll-off's];
    the measurement is the rolled-off accelerometers, ``Cy_raw`` the accelerometers before it
    (rows over the same states), ``filter`` the roll-off's (A, B, C)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    Bw: np.ndarray
    Cz: np.ndarray
    Bf_raw: np.ndarray
    filter: tuple


def design_plant(em: emulation.EmulationModel, speed: float, density: float, rolloff_hz: float = ROLLOFF_HZ) -> DesignPlant:
    if not (math.isfinite(speed) and speed > 0):
        raise ValueError(f"flutter-suppression design speed {speed!r} m/s: must be finite and positive")
    p = sampled_plant(em, speed, density)
    Af, Bf, Cf = rolloff(rolloff_hz)
    na, nf = p.A.shape[0], Af.shape[0]
    A = np.block([[p.A, np.zeros((na, nf))], [Bf @ p.C, Af]])
    B = np.vstack([p.B, np.zeros((nf, 2))])
    C = np.hstack([np.zeros((p.C.shape[0], na)), Cf])
    Bw = np.vstack([p.Bw, np.zeros((nf, p.Bw.shape[1]))])
    Cz = np.hstack([p.Cz, np.zeros((p.Cz.shape[0], nf))])
    Bf_raw = np.vstack([np.zeros((na, Bf.shape[1])), Bf])  # a signal added to the raw accelerometers
    return DesignPlant(A, B, C, Bw, Cz, Bf_raw, (Af, Bf, Cf))


def _behind_rolloff(dp: DesignPlant, Ak, Bk, Ck, Dk, name: str):
    """The controller the loop runs: the roll-off (computed from the raw accelerometers), then
    the law (Ak, Bk, Ck, Dk) on the rolled-off signal."""
    from rig.experiment import DiscreteController

    Af, Bf, Cf = dp.filter
    nf, nk = Af.shape[0], Ak.shape[0]
    Ac = np.block([[Af, np.zeros((nf, nk))], [Bk @ Cf, Ak]])
    Bc = np.vstack([Bf, np.zeros((nk, Bf.shape[1]))])
    Cc = np.hstack([Dk @ Cf, Ck])
    return DiscreteController(Ac, Bc, Cc, np.zeros((2, Bf.shape[1])), DT, name=name, output_unit="N")


def lqg(em: emulation.EmulationModel, speed: float, density: float, *, rolloff_hz: float = ROLLOFF_HZ, name: str = "FS-LQG"):
    """The FS-LQG law at ``speed`` (m/s): a ``DiscreteController`` (4 accelerometers in in/s^2,
    the two aileron forces out in N, 500 Hz) = roll-off, then the filter-form LQG."""
    dp = design_plant(em, speed, density, rolloff_hz)
    A, B, C = dp.A, dp.B, dp.C
    N = A.shape[0]
    Q = dp.Cz.T @ dp.Cz / HALF_STROKE_M ** 2
    R = np.eye(2) / FORCE_RANGE_N ** 2
    P = sla.solve_discrete_are(A, B, Q, R)
    K = np.linalg.solve(R + B.T @ P @ B, B.T @ P @ A)
    W = FORCE_ERROR_N ** 2 * dp.Bw @ dp.Bw.T
    W = W + 1e-9 * np.trace(W) / N * np.eye(N)  # keeps the filter's Riccati equation regular
    V = emulation.accelerometer_noise_in_s2()
    Pf = sla.solve_discrete_are(A.T, C.T, W, V)
    L = Pf @ C.T @ np.linalg.inv(C @ Pf @ C.T + V)
    I = np.eye(N)
    # Filter form: x_k|k = x_k|k-1 + L (yf_k - C x_k|k-1), u_k = -K x_k|k, x_k+1|k = A x_k|k + B u_k.
    return _behind_rolloff(dp, (A - B @ K) @ (I - L @ C), (A - B @ K) @ L, -K @ (I - L @ C), -K @ L, name)


def delta_channel(em: emulation.EmulationModel, speed: float, density: float, U: dict[str, float], n_states: int):
    """(B_d (n, k), C_d (k, n)) of the modal-delta LFT on the design plant's states: each table
    mode's stiffness w_k^2 (1 + 2 U_k delta) (``rig.analysis.lft``'s linearisation, stiffness
    part), split symmetrically, z_k = sqrt(2 |U_k|) w_k eta_k, its force
    -sign(U_k) sqrt(2 |U_k|) w_k w_k' on the mode, held over the sample as the forces are."""
    import control
    from rig.analysis.robustness import held_input_split

    basis = em.tm.basis
    names = [n for n in U if n in basis.names]
    idx = [basis.names.index(n) for n in names]
    u = np.array([U[n] for n in names])
    w = np.sqrt(np.diag(basis.K)[idx])
    gain = np.sqrt(2 * np.abs(u)) * w
    ss = aeroelastic_ss(em, speed, density)
    A = np.asarray(ss.A)
    m = basis.m
    q, r = 0.5 * density * speed ** 2, em.tm.rfa.b_ref / speed
    Minv = np.linalg.inv(basis.M - q * r * r * em.tm.rfa.A[2])
    Bc = np.zeros((A.shape[0], len(idx)))
    Bc[m:2 * m] = -Minv[:, idx] * (np.sign(u) * gain)
    _, G_old, G_new = held_input_split(control.ss(A, Bc, np.zeros((1, A.shape[0])), np.zeros((1, len(idx)))), DT, 0.0)
    Bd = np.zeros((n_states, len(idx)))
    Bd[:A.shape[0]] = G_old + G_new
    Cd = np.zeros((len(idx), n_states))
    Cd[np.arange(len(idx)), idx] = gain
    return Bd, Cd


def _lead_weight(corner_hz: float, top_hz: float, gain: float):
    """(A, B, C, D) of the discrete weight gain (1 + s / w1) / (1 + s / w2) on both aileron
    commands, w1 = 2 pi corner_hz, w2 = 2 pi top_hz (ZOH)."""
    w1, w2 = 2 * math.pi * corner_hz, 2 * math.pi * top_hz
    k = gain * w2 / w1  # W = k + k (w1 - w2) / (s + w2)
    Ad, Bd = _zoh(np.array([[-w2]]), np.array([[1.0]]), DT)
    I = np.eye(2)
    return np.kron(I, Ad), np.kron(I, Bd), np.kron(I, [[k * (w1 - w2)]]), k * I


def hinf(em: emulation.EmulationModel, speed: float, density: float, U: dict[str, float] | None = None, *,
         rolloff_hz: float = ROLLOFF_HZ, name: str = "FS-Hinf-nominal", margin: float = 1.2, noise_at_output: float = 0.01,
         output_rolloff_hz: float | None = 10.0):
    """The FS-Hinf law at ``speed`` (m/s): discrete H-infinity (slycot SB10DD, the central
    controller at ``margin`` x the least gamma found by bisection) on the design plant with the
    modal-delta channel of ``U`` ({mode name: U}; default ``design_U()``, the robust margin's:
    the sandbag uncertainty) beside FS-LQG's
    weights (stroke, force range, force error, accelerometer noise), the force range's weight
    rising tenfold above the design model's top mode (the unmodelled modes above it), then the
    roll-off in front and, as the thesis did after its H-infinity synthesis, a second-order roll-off
    on the commands at ``output_rolloff_hz`` (10 Hz: the synthesis alone left gain at the article's
    90 Hz modes, above the design model, and the rig's interlock stopped it on them).
    ``noise_at_output``: the share of the accelerometer noise also added behind the roll-off
    (SB10DD needs a full-rank measurement noise; the roll-off would otherwise filter all of it).
    Returns (controller, gamma)."""
    from slycot import sb10dd

    U = design_U() if U is None else U
    dp = design_plant(em, speed, density, rolloff_hz)
    n0 = dp.A.shape[0]
    Bd, Cd = delta_channel(em, speed, density, U, n0)
    nd = Bd.shape[1]
    Vh = np.linalg.cholesky(emulation.accelerometer_noise_in_s2())
    # The control weight: 1 / force range up to the model's top mode, rising 10x above it
    # (the modes above [aero] max_mode_hz are not in the design model: unmodelled dynamics).
    top_hz = float(np.max(em.tm.basis.frequencies_hz))
    Aw, Bw_, Cw, Dw = _lead_weight(top_hz, 10 * top_hz, 1 / FORCE_RANGE_N)
    nw = Aw.shape[0]
    n = n0 + nw
    A = np.block([[dp.A, np.zeros((n0, nw))], [np.zeros((nw, n0)), Aw]])
    Bu = np.vstack([dp.B, Bw_])
    pad = lambda M: np.vstack([M, np.zeros((nw, M.shape[1]))])  # noqa: E731
    # inputs [w_delta, stinger force errors (4), accelerometer noise (4), u (2)];
    # outputs [z_delta, displacement / half stroke (4), weighted u (2), measurement (4)].
    B = np.hstack([pad(Bd), pad(FORCE_ERROR_N * dp.Bw), pad(dp.Bf_raw @ Vh), Bu])
    wide = lambda M: np.hstack([M, np.zeros((M.shape[0], nw))])  # noqa: E731
    C = np.vstack([wide(Cd), wide(dp.Cz / HALF_STROKE_M), np.hstack([np.zeros((2, n0)), Cw]), wide(dp.C)])
    D = np.zeros((C.shape[0], B.shape[1]))
    D[nd + 4:nd + 6, -2:] = Dw
    D[-4:, nd + 4:nd + 8] = noise_at_output * Vh
    Cy, By = C[-4:], Bu

    def attempt(gamma: float):
        try:
            _, Ak, Bk, Ck, Dk, *_ = sb10dd(n, B.shape[1], C.shape[0], 2, 4, gamma, A, B, C, D)
        except Exception:  # SlycotArithmeticError: not admissible at this gamma
            return None
        Acl = np.block([[A + By @ Dk @ Cy, By @ Ck], [Bk @ Cy, Ak]])
        return (Ak, Bk, Ck, Dk) if np.max(np.abs(np.linalg.eigvals(Acl))) < 1 else None

    hi = next((g for g in np.geomspace(1e2, GAMMA_MAX, 11) if attempt(g) is not None), None)
    if hi is None:
        raise DesignLimitError(f"{name} at {speed:g} m/s: no admissible H-infinity controller up to gamma = {GAMMA_MAX:g}")
    lo = hi / np.sqrt(10)
    while hi / lo > 1.02:
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if attempt(mid) is None else (lo, mid)
    K = attempt(margin * hi)
    g = margin * hi
    while K is None:  # near the optimum the test is not monotone
        g *= 1.1
        if g > GAMMA_MAX:
            raise DesignLimitError(f"{name} at {speed:g} m/s: no stabilising central controller from gamma = "
                                   f"{margin * hi:.4g} up to {GAMMA_MAX:g} (admissible at {hi:.4g} only)")
        K = attempt(g)
    law = _behind_rolloff(dp, *K, name)
    if output_rolloff_hz is None:
        return law, float(g)
    # The thesis's practice for its H-infinity design: a roll-off added after the synthesis.
    Ao, Bo, Co = rolloff(output_rolloff_hz, channels=2)
    no, nl = Ao.shape[0], law.A.shape[0]
    from rig.experiment import DiscreteController

    Ac = np.block([[law.A, np.zeros((nl, no))], [Bo @ law.C, Ao]])
    Bc = np.vstack([law.B, Bo @ law.D])
    return DiscreteController(Ac, Bc, np.hstack([np.zeros((2, nl)), Co]), np.zeros((2, law.B.shape[1])), DT,
                              name=name, output_unit="N"), float(g)


def closed_loop_poles(em: emulation.EmulationModel, speed: float, density: float, controller) -> np.ndarray:
    """Continuous-equivalent poles (1/s) of the rig's sampled loop (``rig.analysis.robustness.rig_loop``:
    hold, command delay, current loop, ADXL203 filter) on the configuration's aeroelastic model at
    ``speed`` with a ``DiscreteController`` (4 in, 2 out)."""
    from rig.analysis.robustness import rig_loop

    loop = rig_loop(_Plant(aeroelastic_ss(em, speed, density)), controller)
    return _continuous(np.linalg.eigvals(loop.A))


def noise_floor(em: emulation.EmulationModel, speed: float, density: float, controller) -> np.ndarray | None:
    """The stinger encoders' stationary RMS (m, (4,)) in the rig's sampled loop (as
    ``closed_loop_poles``) on the configuration's aeroelastic model at ``speed`` with
    ``controller``, driven by the accelerometer noise the law reads (the thesis's covariance):
    the floor a free decay sinks into with the law on. None when the loop is not stable."""
    from rig.analysis.robustness import rig_loop

    loop = rig_loop(_Plant(aeroelastic_ss(em, speed, density)), controller)
    if np.max(np.abs(np.linalg.eigvals(loop.A))) >= 1:
        return None
    V = emulation.accelerometer_noise_in_s2()
    X = sla.solve_discrete_lyapunov(loop.A, loop.Bv @ V @ loop.Bv.T)
    m = em.tm.basis.m
    Ce = np.zeros((len(STINGERS), loop.A.shape[0]))
    Ce[:, :m] = em.Bh.T  # the encoders read each stinger's stroke: its attachment's motion along it
    return np.sqrt(np.maximum(np.diag(Ce @ X @ Ce.T), 0.0))


def _continuous(z: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore", invalid="ignore"):  # the held command's states sit at z = 0
        return np.log(z.astype(complex)) / DT


def growth(poles: np.ndarray) -> tuple[float, float]:
    """(the largest real part in 1/s, that pole's frequency in Hz)."""
    i = int(np.argmax(poles.real))
    return float(poles[i].real), float(abs(poles[i].imag) / (2 * math.pi))


def closed_loop_flutter(em: emulation.EmulationModel, density: float, speeds, design) -> tuple[float | None, float | None]:
    """The first speed of ``speeds`` (m/s, increasing) at which the loop with ``design(speed)``
    (a controller, or None for the open loop) has a growing pole, linearly interpolated from the
    speed before; (None, None) when it stays stable."""
    prev = None
    for U in np.asarray(speeds, dtype=float):
        ctrl = design(U)
        if ctrl is None:
            g, f = growth(_continuous(np.linalg.eigvals(sampled_plant(em, U, density).A)))
        else:
            g, f = growth(closed_loop_poles(em, U, density, ctrl))
        if g > 0:
            if prev is None:
                return float(U), f
            U0, g0 = prev
            return float(U0 + (U - U0) * (-g0) / (g - g0)), f
        prev = (U, g)
    return None, None


NAMES = ("FS-LQG", "FS-LQG-nominal", "FS-Hinf", "FS-Hinf-nominal", "FS-Hinf-set")
HINF_NAMES = ("FS-Hinf", "FS-Hinf-nominal", "FS-Hinf-set")  # the laws with a design uncertainty U
ROBUST_NAMES = ("FS-Hinf", "FS-Hinf-set")  # designed on a robust_suppression.DesignSet
OPT_IN = ("FS-Hinf-set",)  # in the suite, not in a campaign's default loops (README: FS-Hinf on the bag set)


class Superposed:
    """The dry wind tunnel with a suppression controller on top: the emulator's four stinger
    forces plus the controller's two aileron forces, one rig controller (``outputs = "all"``,
    N). The emulator's estimator is told the control forces too (the DAQ knows what it commands),
    so its model of the applied modal force stays whole."""

    output_unit = "N"
    outputs = "all"
    n_inputs = 4
    n_outputs = 4

    def __init__(self, emulator: emulation.Emulator, controller):
        self.emulator, self.controller = emulator, controller
        self.dt = emulator.dt
        self.name = f"{emulator.name}+{controller.name}"

    def reset(self) -> None:
        self.emulator.reset()
        self.controller.reset()

    def step(self, y: np.ndarray) -> np.ndarray:
        f = np.array(self.emulator.step(y), dtype=float)
        u = self.controller.step(y)
        f[list(AILERONS)] += u
        extra = np.zeros(4)
        extra[list(AILERONS)] = u
        self.emulator.add_applied(extra)
        return f


def scheduled(name: str, em: emulation.EmulationModel, nominal: emulation.EmulationModel | None, density: float,
              U: dict[str, float] | None = None, design=None):
    """speed -> the named suppression law at that speed: ``FS-LQG`` on the tested
    configuration's own model ``em``; ``FS-LQG-nominal``, ``FS-Hinf-nominal`` and the robust
    ``FS-Hinf`` and ``FS-Hinf-set`` (``robust_suppression.hinf_worst_case``) on ``nominal``
    (configuration 0's: the design does not know the sandbags); ``U`` FS-Hinf-nominal's design
    uncertainty (default ``design_U()``, the model's parameter file's); ``design`` the robust laws'
    ``robust_suppression.DesignSet`` (required for them: ``robust_suppression.design_set(..., name)``)."""
    if name not in NAMES:
        raise ValueError(f"suppression controller {name!r}: expected one of {', '.join(NAMES)}")
    model = em if name == "FS-LQG" else nominal
    if model is None:
        raise ValueError(f"{name}: needs the nominal configuration's model")
    if name in ROBUST_NAMES:
        if design is None:
            raise ValueError(f"{name}: needs its design set (rig.aero.robust_suppression.design_set)")
        from rig.aero.robust_suppression import hinf_worst_case

        return lambda V: hinf_worst_case(model, float(V), density, design, name=name)[0]
    if name in HINF_NAMES:
        U = design_U() if U is None else U
        return lambda V: hinf(model, float(V), density, U, name=name)[0]
    return lambda U: lqg(model, float(U), density, name=name)


def configuration_models(parameters=None, max_mode_hz: float | None = None):
    """(the [aero] density in kg/m^3, config -> that configuration's ``EmulationModel``) of the
    ``parameters`` file (None: the model's); ``max_mode_hz`` (Hz): keep every mode below it in
    place of ``[aero] max_mode_hz`` (a wider basis for a truncation check, the same pipeline)."""
    import rig
    from rig.aero import ironbird, tunnel
    from rig.model import params as pm

    if max_mode_hz is not None and (isinstance(max_mode_hz, bool) or not isinstance(max_mode_hz, (int, float))
                                    or not math.isfinite(max_mode_hz) or max_mode_hz <= 0):
        raise ValueError(f"configuration_models: max_mode_hz {max_mode_hz!r} Hz must be a finite positive frequency")
    prm = pm.load(parameters) if parameters else pm.load()
    aero = ironbird.aero_parameters(prm.source)
    aero = aero if max_mode_hz is None else {**aero, "max_mode_hz": float(max_mode_hz)}
    setup = ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], [10.0, 20.0])

    def model(c: int) -> emulation.EmulationModel:
        article = rig.build_article(prm, setup.configuration(c))
        return emulation.build(tunnel.build(setup, c, article), article)

    return aero["density"], model


def predicted_flutter(configs=range(7), laws=NAMES, speeds=np.arange(28.0, 72.0, 2.0), parameters=None):
    """The analysis's closed-loop flutter speeds: {(config, law): (speed m/s or None, frequency Hz
    or None, note)}, each law redesigned at every speed of ``speeds`` (m/s) and closed on the
    configuration's own aeroelastic model in the rig's sampled loop; law "none" is the open loop
    (on a 0.25 m/s grid). A law that cannot be designed at a speed ends its search there (note
    "design limit")."""
    from rig.aero.robust_suppression import design_set
    from rig.model import configurations as cf, params as pm

    rho, model = configuration_models(parameters)
    nominal = model(0)
    prm = pm.load(parameters) if parameters else pm.load()
    robust = {n: design_set(prm, cf.load_all(prm), nominal, design_U(parameters), n) for n in laws if n in ROBUST_NAMES}
    out = {}
    for c in configs:
        em = nominal if c == 0 else model(c)
        out[(c, "none")] = (*closed_loop_flutter(em, rho, np.arange(speeds[0] - 5, speeds[0] + 15, 0.25), lambda U: None), "")
        for law in laws:
            design, done = scheduled(law, em, nominal, rho, U=design_U(parameters) if law in HINF_NAMES else None,
                                     design=robust.get(law)), []

            def tracked(U, design=design, done=done):
                ctrl = design(U)
                done.append(U)
                return ctrl

            try:
                v, f = closed_loop_flutter(em, rho, speeds, tracked)
                out[(c, law)] = (v, f, "" if v is not None else f"stable up to {speeds[-1]:g} m/s")
            except DesignLimitError:
                last = f"stable up to {done[-1]:g} m/s, " if done else ""
                out[(c, law)] = (None, None, f"{last}no design above")
    return out
