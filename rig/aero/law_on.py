"""A flutter test with a control law on: what the law's commands go through and how the run is judged.

A suppression law near the flutter speed commands tenths of a newton and feeds the accelerometer
noise to the stingers, so its runs differ from the open loop's in two ways the wind tunnel
(``rig.aero.wind_tunnel``) accounts for here: the commands go through the deadzone inverse
(``law_force_lookup``), and the free decay sinks into the law's own random response, the noise
floor (``rig.aero.suppression.noise_floor``), which an identification on the record would read as
a pole near zero damping. The open loop's rules are unchanged.
"""

from __future__ import annotations

import numpy as np

from rig.aero import emulation, suppression

# With a control law on, the law feeds the accelerometer noise to the stingers and the free decay
# sinks into a stationary random response (rig.aero.suppression.noise_floor). A record at that
# floor holds no growth rate: an identification there reads the random response as a pole near
# zero damping (README, Active flutter suppression). A period counts while
# its encoder RMS exceeds this multiple of the floor's on some channel: the free response's power
# then at least three times the noise's.
FLOOR_FACTOR = 2.0
# With a law on, a run's growth rate is its free decay's envelope's (``envelope_growth``, from the
# burst's end); a decay that starts inside the floor is not identified (the law's response buries it).
AT_FLOOR = "not identified (at the law's noise floor)"


def law_force_lookup(controller: str | None) -> str:
    """The force lookup of a flutter test with ``controller`` (a suite name, a file, "none" or
    None): ``deadzone-inverse`` with a control law, ``amplitude`` (the thesis's) without one.
    A suppression law's commands near the flutter speed are tenths of a newton, buried in the
    accelerometer noise: the amplitude curves' inverse scales them by the first grid segment's
    slope into the deadzone, so the law would run well under its design gain (README,
    Active flutter suppression: the coil force against the command on the rig)."""
    return "amplitude" if controller in (None, "none") else "deadzone-inverse"


def closed_loop_root(em: emulation.EmulationModel, speed: float, density: float, law, p_open: complex) -> complex:
    """The watched root with a control law on: the pole of the rig's sampled loop on the
    configuration's model (``suppression.closed_loop_poles``) nearest the open loop's root
    ``p_open`` (1/s) in frequency. The identification picks the decay's pole nearest the
    watched root: the open loop's, growing above V_f, would draw it to a growing pole."""
    poles = suppression.closed_loop_poles(em, speed, density, law)
    poles = poles[np.isfinite(poles) & (poles.imag > 0)]
    return complex(poles[np.argmin(np.abs(poles.imag - abs(p_open.imag)))])


def estimate_counts(encoders: np.ndarray, period_n: int, floor_m: np.ndarray | None) -> bool:
    """Whether the on-line growth estimate on ``encoders`` (n, 4) m counts, with a law's noise
    floor ``floor_m`` (4,) m RMS (always without one, the open loop): the last period
    (``period_n`` samples) must stand out of the floor by ``FLOOR_FACTOR`` on some channel, and
    the last two periods must not be smaller than the two before (RMS over the channels). The second rule is for
    the closed loop's closely spaced poles: the estimator's pole beside the regulator's, a few
    hundredths of a hertz apart, beat over tens of seconds, and an identification on a shorter
    record can read the beat as one growing pole while the response shrinks (README)."""
    if floor_m is None:
        return True
    y = np.asarray(encoders, dtype=float)
    last = y[-period_n:].std(axis=0)
    if np.max(last / np.maximum(floor_m, 1e-12)) < FLOOR_FACTOR:
        return False
    if len(y) < 4 * period_n:
        return True
    return bool(np.linalg.norm(y[-2 * period_n:].std(axis=0)) >= np.linalg.norm(y[-4 * period_n:-2 * period_n].std(axis=0)))


def envelope_growth(encoders: np.ndarray, start: int, period_n: int, floor_m: np.ndarray) -> float | None:
    """The free decay's growth rate (1/s) from its envelope, with a law's noise floor ``floor_m``
    (4,) m RMS: the least-squares slope of log RMS per period (``period_n`` samples from
    ``start``, over the four channels, the floor's power taken off) against time, over the
    periods that stand out of the floor by ``FLOOR_FACTOR`` and the first that does not (a decay
    that sinks into the floor is decaying, and that period bounds its rate); None when the first
    period does not stand out or fewer than two periods are in. Periods average the closed
    loop's beating poles, and the floor is left out instead of being fitted as a pole."""
    y = np.asarray(encoders, dtype=float)
    t, logs = [], []
    for k in range(start, len(y) - period_n + 1, period_n):
        rms = y[k:k + period_n].std(axis=0)
        above = np.max(rms / np.maximum(floor_m, 1e-12)) >= FLOOR_FACTOR
        if not above and not t:
            return None
        power = np.sum(rms ** 2) - np.sum(floor_m ** 2)
        t.append((k + period_n / 2) / 500.0)
        logs.append(0.5 * np.log(max(power, 0.25 * np.sum(floor_m ** 2))))
        if not above:
            break
    if len(t) < 2:
        return None
    return float(np.polyfit(t, logs, 1)[0])
