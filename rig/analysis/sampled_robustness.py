"""Modal-delta robustness of the loop as the rig runs it, and the prediction it makes per configuration.

The family is the rig's full linear model (every mode of the linearised nominal article, the
suspension and the modes above Table A included) with each perturbed mode's frequency
w_k (1 + U_k delta) (Callahan 2019, section 6; one repeated real delta): the measured U on the
table modes, and on the elastic out-of-table modes below the sensor band the thesis's definition
of U fitted to the twin's own survey (``rig.analysis.mode_uncertainty.rig_U``, the ``U`` the
callers pass); the suspension modes and those above the band are left as they are. Each member is closed with the discrete
controller in the rig's sampled loop (``rig.analysis.robustness.rig_loop``: held input, computational
delay, amplifier current loop, ADXL203 filter).

- Robust stability: delta swept in both directions from 0 until the sampled loop's spectral
  radius reaches 1 (``instability``, with the frequency and mode where it does) or the family
  ends (``sweep limit``: a mode's stiffness 1 + 2 U delta reaches zero, or 500 % of a unit delta).
- Robust performance, the same way: the criterion sup_w ||S P|| < sup_w ||P|| of that member
  (Callahan 2019, section 8), both on the sampled loop's frequency response up to 60 Hz.
- For one real scalar delta the exact structured singular value's stability margin is the
  smallest |delta| at which a closed-loop eigenvalue reaches the unit circle, which is what the
  sweep finds (to its bisection tolerance): ``rs`` is the exact repeated-real mu margin of the
  sampled model.
- Prediction for a configuration: its fitted delta inside the stable interval, and the least
  damped pole of the family member at that delta.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rig.model.modal import RIGID_BODY_LIMIT_HZ
from rig.analysis.modal_model import ModalModel, ModelError
from rig.model.reference import MODE_NAMES
from rig.analysis.robustness import DELTA_CAP, OMEGA, largest_pole, rig_loop

INSTABILITY, PERFORMANCE, SWEEP_LIMIT = "instability", "performance", "sweep limit"
STEP = 0.1  # delta grid before bisection (an unstable interval narrower than this can be missed)
TOL = 1e-3


def mode_near(plant: ModalModel, frequency_hz: float) -> str:
    """The plant's mode nearest a frequency: a table mode's name, ``suspension`` or ``out-of-table``, and its frequency."""
    i = int(np.argmin(np.abs(np.asarray(plant.frequencies_hz) - frequency_hz)))
    f, name = float(plant.frequencies_hz[i]), plant.names[i]
    kind = "suspension" if f < RIGID_BODY_LIMIT_HZ else (name if name in MODE_NAMES else "out-of-table")
    return f"{kind} {f:.1f} Hz"


@dataclass(frozen=True)
class Failure:
    """Where a criterion fails along one direction of delta."""

    delta: float  # |delta| of the first failure, or of the sweep's end
    limit: str  # instability, performance or sweep limit
    frequency_hz: float = math.nan  # of the failing pole or gain peak (nan at the sweep limit)
    mode: str = ""  # the plant's mode nearest that frequency


@dataclass(frozen=True)
class SampledMargins:
    rs_minus: Failure  # delta < 0: frequencies raised (U < 0)
    rs_plus: Failure
    rp_minus: Failure
    rp_plus: Failure

    @staticmethod
    def _binding(a: Failure, b: Failure) -> Failure:
        return a if a.delta <= b.delta else b

    @property
    def rs(self) -> Failure:
        return self._binding(self.rs_minus, self.rs_plus)

    @property
    def rp(self) -> Failure:
        return self._binding(self.rp_minus, self.rp_plus)

    def admits(self, delta: float) -> bool:
        """Predicted stable at ``delta``: inside the stable interval (-rs_minus, rs_plus)."""
        return -self.rs_minus.delta < delta < self.rs_plus.delta


def sweep_end(U: dict[str, float], direction: float, cap: float = DELTA_CAP) -> float:
    """The largest |delta| along ``direction`` before a mode's stiffness 1 + 2 U delta reaches zero."""
    ends = [1.0 / (2 * abs(u)) for u in U.values() if u * direction < 0]
    return min([cap] + [e * (1 - 1e-6) for e in ends])


def first_failure(test, direction: float, end: float) -> Failure:
    """First failure of test(delta) -> None (passes) or (limit, frequency_hz, mode) along ``direction``."""
    bad = test(0.0)
    if bad is not None:
        return Failure(0.0, *bad)
    prev, d = 0.0, STEP
    while prev < end:
        d = min(d, end)
        bad = test(direction * d)
        if bad is not None:
            lo, hi = prev, d
            while hi - lo > TOL:
                mid = 0.5 * (lo + hi)
                got = test(direction * mid)
                lo, hi, bad = (mid, hi, bad) if got is None else (lo, mid, got)
            return Failure(lo, *bad)
        prev, d = d, d + STEP
    return Failure(end, SWEEP_LIMIT)


def least_damped(z: np.ndarray, dt: float, min_hz: float = 0.1) -> tuple[float, float]:
    """(frequency in Hz, damping ratio) of the least damped oscillatory pole of a discrete loop above ``min_hz``."""
    s = np.log(z.astype(complex)) / dt
    osc = s[(s.imag > 2 * np.pi * min_hz)]
    if not len(osc):
        return math.nan, math.nan
    zeta = -osc.real / np.abs(osc)
    i = int(np.argmin(zeta))
    return float(abs(osc[i].imag) / (2 * np.pi)), float(zeta[i])


def _gain_peak(loop, omega: np.ndarray) -> tuple[float, float]:
    """(sup sigma_max, frequency in Hz of it) of the loop's disturbance-to-accelerometer response."""
    lam, V = np.linalg.eig(loop.A)
    CV, VB = loop.Cy @ V, np.linalg.solve(V, loop.Bw)
    z = np.exp(1j * omega * loop.dt)
    H = np.einsum("ij,wj,jk->wik", CV, 1.0 / (z[:, None] - lam[None, :]), VB)
    s = np.linalg.svd(H, compute_uv=False)[:, 0]
    i = int(np.argmax(s))
    return float(s[i]), float(omega[i] / (2 * np.pi))


def _grid(plant: ModalModel, omega=OMEGA) -> np.ndarray:
    """OMEGA refined around each mode below 60 Hz, where a lightly damped peak falls between points."""
    w = 2 * np.pi * np.asarray(plant.frequencies_hz)
    w = w[(w > omega[0]) & (w < omega[-1])]
    return np.unique(np.concatenate([omega] + [wk * np.linspace(0.9, 1.1, 41) for wk in w]))


def sampled_sweep(full: ModalModel, controller, U: dict[str, float], performance: bool = True, **loop) -> SampledMargins:
    """Robust stability and performance of ``controller`` (a DiscreteController) on the full model's delta family."""
    from rig.experiment import DiscreteController

    zero = DiscreteController(np.zeros((0, 0)), np.zeros((0, 4)), np.zeros((2, 0)), np.zeros((2, 4)), controller.dt)

    def member(delta: float):
        try:
            return full.perturbed(delta, U)
        except ModelError:
            return None

    def unstable(delta: float):
        p = member(delta)
        if p is None:
            return SWEEP_LIMIT, math.nan, ""
        rho, f = largest_pole(np.linalg.eigvals(rig_loop(p, controller, **loop).A), controller.dt)
        if rho < 1.0:
            return None
        return INSTABILITY, f, mode_near(p, f)

    def underperforms(delta: float):
        bad = unstable(delta)
        if bad is not None:
            return bad
        p = member(delta)
        grid = _grid(p)
        closed, f = _gain_peak(rig_loop(p, controller, **loop), grid)
        open_, _ = _gain_peak(rig_loop(p, zero, **loop), grid)
        return None if closed < open_ else (PERFORMANCE, f, mode_near(p, f))

    ends = {d: sweep_end({n: u for n, u in U.items() if n in full.names}, d) for d in (-1.0, 1.0)}
    rs = [first_failure(unstable, d, ends[d]) for d in (-1.0, 1.0)]
    rp = [first_failure(underperforms, d, ends[d]) for d in (-1.0, 1.0)] if performance else [Failure(math.nan, "not evaluated")] * 2
    return SampledMargins(rs[0], rs[1], rp[0], rp[1])


def continuous_sweep(model: ModalModel, K, U: dict[str, float]) -> SampledMargins:
    """The thesis's sweep on a continuous model (the design model): the same rules, the closed loop
    of ``K`` (u = K y) in continuous time, performance on ``rig.analysis.robustness.OMEGA`` refined at the modes."""
    from rig.analysis.modal_model import CONTROL_INPUTS
    from rig.analysis.robustness import sensitivities, sigma_max
    from rig.analysis.statespace import closed_loop_A, freqresp

    def unstable(delta: float):
        try:
            p = model.perturbed(delta, U)
        except ModelError:
            return SWEEP_LIMIT, math.nan, ""
        lam = np.linalg.eigvals(closed_loop_A(p.ss(CONTROL_INPUTS), K))
        i = int(np.argmax(lam.real))
        if lam[i].real < 0:
            return None
        f = float(abs(lam[i].imag) / (2 * np.pi))
        return INSTABILITY, f, mode_near(p, f)

    def underperforms(delta: float):
        bad = unstable(delta)
        if bad is not None:
            return bad
        p = model.perturbed(delta, U)
        grid = _grid(p)
        Pj = freqresp(p.ss(CONTROL_INPUTS), grid)
        S, _ = sensitivities(Pj, freqresp(K, grid))
        sp = sigma_max(S @ Pj)
        i = int(np.argmax(sp))
        if sp[i] < np.max(sigma_max(Pj)):
            return None
        f = float(grid[i] / (2 * np.pi))
        return PERFORMANCE, f, mode_near(p, f)

    ends = {d: sweep_end({n: u for n, u in U.items() if n in model.names}, d) for d in (-1.0, 1.0)}
    rs = [first_failure(unstable, d, ends[d]) for d in (-1.0, 1.0)]
    rp = [first_failure(underperforms, d, ends[d]) for d in (-1.0, 1.0)]
    return SampledMargins(rs[0], rs[1], rp[0], rp[1])


@dataclass(frozen=True)
class Prediction:
    stable: bool
    frequency_hz: float  # least damped pole of the family member at the fitted delta
    damping_ratio: float


def predict(full: ModalModel, controller, U: dict[str, float], margins: SampledMargins, delta: float, **loop) -> Prediction:
    """The analysis's prediction for a configuration whose fitted delta is ``delta``."""
    try:
        p = full.perturbed(delta, U)
    except ModelError:
        return Prediction(False, math.nan, math.nan)
    f, zeta = least_damped(np.linalg.eigvals(rig_loop(p, controller, **loop).A), controller.dt)
    return Prediction(margins.admits(delta), f, zeta)


def response_growth(accel_in_s2: np.ndarray, rate_hz: float, window_s: float = 2.0) -> float:
    """RMS of the accelerometers over a run's last ``window_s`` over their RMS over the same length
    after the first ``window_s`` (past the start's transient): about 1 for a stable loop under a
    steady excitation, growing as exp(sigma T) for an unstable one."""
    n = int(round(window_s * rate_hz))
    a = np.asarray(accel_in_s2, dtype=float)
    if len(a) < 3 * n:
        return math.nan
    a = a - a[n:].mean(axis=0)
    return float(np.sqrt(np.mean(a[-n:] ** 2)) / max(np.sqrt(np.mean(a[n:2 * n] ** 2)), 1e-12))


GROWTH_LIMIT = 1.5  # response_growth above this: the response grows
CHECK_AMPLITUDE_V = 1.0  # the campaign's white-noise level: below it the aileron commands stay in the deadzone


@dataclass(frozen=True)
class Verdict:
    status: str  # the run's: ok, or aborted by the interlock
    growth: float  # response_growth of the run (nan when it aborted)
    stable: bool  # completed and did not grow


def rig_verdict(article, controller, duration_s: float, seed: int = 0) -> Verdict:
    """A closed-loop run on the rig under the campaign's excitation (1 V rms white noise on the gust
    pair throughout): stable when the interlock lets it complete and its response does not grow by
    more than GROWTH_LIMIT. The level matters: the actuators' deadzone opens the loop for commands
    under about 0.25 V (at 0.5 V every design's run is the open loop's)."""
    from rig.experiment import signals
    from rig.experiment import run_experiment

    if not duration_s >= 6.0:
        raise ValueError(f"check run of {duration_s!r} s: needs at least 6 s (three 2 s windows)")
    volts = signals.excitation("white-noise", duration_s, CHECK_AMPLITUDE_V, seed=seed)
    run = run_experiment(article, volts, controller, seed=seed)
    growth = response_growth(run["accel_in_s2"], run.sample_rate_hz) if run.status == "ok" else math.nan
    return Verdict(run.status, growth, run.status == "ok" and growth < GROWTH_LIMIT)
