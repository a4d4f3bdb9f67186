"""The four ADXL203 wing-tip accelerometers and their calibration to in/s^2.

``ADXL203Bank.measure`` turns the specific force along each sensing axis (m/s^2, gravity
included as a real sensor feels it: +G when the axis points up at rest) into the volts on the
sensor's output pin, per DAQ sample:

    clip to +/-1.7 g (the sensing element's range) -> single-pole output filter (bandwidth set
    by the output capacitor, 50 Hz) -> sensitivity (V/g) + zero-g bias (V) + slow bias drift
    + correlated Gaussian noise with covariance V (V^2, the thesis's measured matrix)

The DAQ's 16-bit quantisation is applied by the caller (rig.hardware.daq.quantize). Each unit's
sensitivity and bias differ slightly (seeded). Powered at 5 V the ADXL203 gives about 1 V/g
around a 2.5 V zero-g output; those are the nominal values.

Calibration follows the thesis: a static calibration at 90 degree increments (+1 g, 0, -1 g)
gives each channel's gain (V/g) and offset (V); before each experiment a tare re-zeroes the
offset from a still record.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numpy as np
from scipy.signal import lfilter

from rig.hardware.daq import SAMPLE_RATE_HZ, quantize, quantize_values
from rig.model.reference import noise_covariance_v2

G = 9.80665            # standard gravity (m/s^2)
IN_PER_M = 1 / 0.0254  # inches per metre
RANGE_G = 1.7          # ADXL203 measurement range (g)
N_CHANNELS = 4

SENSITIVITY_V_PER_G = 1.0   # nominal at 5 V supply
ZERO_G_BIAS_V = 2.5         # nominal at 5 V supply
BANDWIDTH_HZ = 50.0         # output filter: 0.1 uF on each output pin
SENSITIVITY_SPREAD = 0.02   # unit-to-unit spread (relative standard deviation)
BIAS_SPREAD_V = 0.03        # unit-to-unit zero-g bias spread (V, standard deviation)
DRIFT_WALK_V_PER_RT_S = 3e-4    # bias random walk (V/sqrt(s)): about 3 mV after 100 s
DRIFT_SINE_V = 2e-3             # slow (thermal) bias oscillation amplitude (V)
DRIFT_PERIOD_S = 600.0          # its period (s), +/-20 % per unit


class ADXL203Bank:
    """Four ADXL203 channels (one sensing axis each), stepped once per DAQ sample of ``dt`` s.

    Every random draw comes from ``seed``: the units' sensitivities and biases, the drift and
    the noise (separate streams, so ``measure_block`` draws exactly what repeated ``measure``
    calls would). ``noise_cov_v2`` (4x4, V^2) defaults to the thesis's V.
    """

    def __init__(self, seed: int = 0, noise_cov_v2=None, dt: float = 1 / SAMPLE_RATE_HZ):
        if not dt > 0:
            raise ValueError(f"ADXL203Bank time step {dt!r} s must be positive")
        self.seed, self.dt = int(seed), float(dt)
        cov = noise_covariance_v2() if noise_cov_v2 is None else np.asarray(noise_cov_v2, dtype=float)
        if cov.shape != (N_CHANNELS, N_CHANNELS) or not np.allclose(cov, cov.T):
            raise ValueError(f"noise covariance must be a symmetric {N_CHANNELS}x{N_CHANNELS} matrix (V^2), got shape {cov.shape}")
        self.noise_cov_v2 = cov
        self._chol = np.linalg.cholesky(cov)  # raises LinAlgError unless positive definite
        units, self._noise_seq, self._drift_seq = np.random.SeedSequence([self.seed, 0xAD203]).spawn(3)
        rng = np.random.default_rng(units)
        self.sensitivity_v_per_g = SENSITIVITY_V_PER_G * (1 + SENSITIVITY_SPREAD * np.clip(rng.standard_normal(N_CHANNELS), -2.5, 2.5))
        self.bias_v = ZERO_G_BIAS_V + BIAS_SPREAD_V * np.clip(rng.standard_normal(N_CHANNELS), -2.5, 2.5)
        self._drift_period_s = DRIFT_PERIOD_S * rng.uniform(0.8, 1.2, N_CHANNELS)
        self._drift_phase = rng.uniform(0, 2 * np.pi, N_CHANNELS)
        self._a = np.exp(-2 * np.pi * BANDWIDTH_HZ * self.dt)  # output filter pole per sample
        self.reset()

    def reset(self) -> None:
        """Power-on: filter empty (it starts at the first input), drift and noise from the seed."""
        self._noise = np.random.default_rng(self._noise_seq)
        self._drift = np.random.default_rng(self._drift_seq)
        self._y = None
        self._walk = np.zeros(N_CHANNELS)
        self._k = 0
        self.saturated = np.zeros(N_CHANNELS, dtype=bool)

    def drift_v(self, k: np.ndarray) -> np.ndarray:
        """The slow sinusoidal part of the bias drift (V) at sample indices k (m,) -> (m, 4)."""
        t = np.asarray(k, dtype=float)[:, None] * self.dt
        return DRIFT_SINE_V * np.sin(2 * np.pi * t / self._drift_period_s + self._drift_phase)

    def measure(self, accel_m_s2) -> np.ndarray:
        """Output volts (4,) for one sample of specific force along each sensing axis (4,), m/s^2."""
        return self.measure_block(np.asarray(accel_m_s2, dtype=float)[None, :])[0]

    def measure_block(self, accel_m_s2) -> np.ndarray:
        """Output volts (m, 4) for m consecutive samples (m, 4), m/s^2; ``saturated`` is the last's."""
        a = np.asarray(accel_m_s2, dtype=float)
        if a.ndim != 2 or a.shape[1] != N_CHANNELS:
            raise ValueError(f"expected accelerations of shape (m, {N_CHANNELS}) in m/s^2, got {a.shape}")
        g = a / G
        sat = np.abs(g) > RANGE_G
        g = np.clip(g, -RANGE_G, RANGE_G)
        if self._y is None:  # powered up at rest: the output filter starts settled
            self._y = g[0].copy()
        y, zf = lfilter([1 - self._a], [1.0, -self._a], g, axis=0, zi=self._a * self._y[None, :])
        self._y = y[-1].copy()
        m = len(a)
        steps = self._drift.standard_normal((m, N_CHANNELS)) * (DRIFT_WALK_V_PER_RT_S * np.sqrt(self.dt))
        walk = self._walk + np.cumsum(steps, axis=0)
        self._walk = walk[-1].copy()
        noise = self._noise.standard_normal((m, N_CHANNELS)) @ self._chol.T
        k = self._k + np.arange(m)
        self._k += m
        self.saturated = sat[-1].copy()
        return self.bias_v + walk + self.drift_v(k) + self.sensitivity_v_per_g * y + noise

    def sampler(self, n: int) -> "BankSampler":
        """The bank and the DAQ's converter for n samples, one at a time (the per-sample loop's)."""
        return BankSampler(self, n)


class BankSampler:
    """``ADXL203Bank.measure`` and ``daq.quantize``, one sample at a time, for n samples.

    The bank's output is affine in its filtered input: v = [bias + drift + noise] + S y, with
    y the single-pole filter of the clipped specific force (g). The bracket does not depend on
    the input, so a copy of the bank draws it for the whole run at once (measure_block of
    zeros: the same random streams); each sample then only filters its input. The bank itself
    is left untouched.
    """

    def __init__(self, bank: ADXL203Bank, n: int):
        twin = copy.deepcopy(bank)
        self.additive = twin.measure_block(np.zeros((n, N_CHANNELS))) if n else np.zeros((0, N_CHANNELS))
        self.sens = np.asarray(bank.sensitivity_v_per_g, dtype=float).copy()
        self._sens = self.sens.tolist()
        self.a = float(bank._a)
        self.b = 1.0 - self.a
        self.y = None

    def step(self, accel_m_s2, j: int) -> tuple[list[float], np.ndarray | None]:
        """Quantised volts (4 floats) and the saturation flags (4,), None when none saturates,
        for sample j. Raises FloatingPointError on a non-finite input. On Python floats: the
        same IEEE operations as the block form, without numpy's per-call cost on 4 values."""
        g = [x / G for x in accel_m_s2.tolist()]
        saturated = None
        for x in g:
            if not -RANGE_G <= x <= RANGE_G:  # also catches NaN: the rare path, checked whole
                if not all(math.isfinite(x) for x in g):
                    raise FloatingPointError("non-finite acceleration")
                saturated = np.array([abs(x) > RANGE_G for x in g])
                g = [min(max(x, -RANGE_G), RANGE_G) for x in g]
                break
        a, b, y = self.a, self.b, self.y
        self.y = y = g if y is None else [b * gi + a * yi for gi, yi in zip(g, y)]
        return quantize_values([c + s * yi for c, s, yi in zip(self.additive[j].tolist(), self._sens, y)]), saturated


@dataclass
class AccelCalibration:
    """Per-channel gain (V/g) and offset (V), arrays of shape (4,): a = (v - offset) / gain."""

    gain_v_per_g: np.ndarray
    offset_v: np.ndarray

    def __post_init__(self):
        self.gain_v_per_g = np.asarray(self.gain_v_per_g, dtype=float)
        self.offset_v = np.asarray(self.offset_v, dtype=float)
        if np.any(self.gain_v_per_g == 0):
            raise ValueError(f"accelerometer gain {self.gain_v_per_g.tolist()} V/g has a zero")

    def volts_to_g(self, volts) -> np.ndarray:
        return (np.asarray(volts, dtype=float) - self.offset_v) / self.gain_v_per_g

    def volts_to_in_s2(self, volts) -> np.ndarray:
        """Acceleration (in/s^2), shape like ``volts`` (..., 4) (the loop's units in the thesis)."""
        return self.volts_to_g(volts) * (G * IN_PER_M)

    def in_s2_scale(self) -> tuple[np.ndarray, np.ndarray]:
        """(gain, offset), each (4,), with in/s^2 = (volts - offset) * gain: the loop's form."""
        gain = self.volts_to_in_s2(np.ones(N_CHANNELS)) - self.volts_to_in_s2(np.zeros(N_CHANNELS))
        return gain, self.offset_v.copy()


def static_calibration(bank: ADXL203Bank, seconds_per_position: float = 2.0, settle_s: float = 0.2) -> AccelCalibration:
    """The virtual static calibration at 90 degree increments: +1 g, 0 g, -1 g.

    Each position is held ``seconds_per_position`` (the first ``settle_s`` discarded while the
    output filter settles), sampled through the DAQ's 16-bit converter and averaged; gain and
    offset come from a least-squares line through the three points. Runs on a copy of the
    bank, so the bank passed in (its drift, noise stream and filter) is left untouched.
    """
    b = copy.deepcopy(bank)
    n, skip = int(round(seconds_per_position / b.dt)), int(round(settle_s / b.dt))
    if skip >= n:
        raise ValueError(f"static calibration: settle time {settle_s} s must be shorter than the {seconds_per_position} s per position")
    levels = np.array([1.0, 0.0, -1.0])
    means = []
    for g in levels:
        v = quantize(b.measure_block(np.full((n, N_CHANNELS), g * G)))
        means.append(v[skip:].mean(axis=0))
    means = np.array(means)  # (3, 4)
    A = np.c_[levels, np.ones(3)]
    coef = np.linalg.lstsq(A, means, rcond=None)[0]
    return AccelCalibration(gain_v_per_g=coef[0], offset_v=coef[1])


def tare(calibration: AccelCalibration, volts_still) -> AccelCalibration:
    """Re-zero the offsets from a still record (n, 4) of volts, keeping the gains.

    At rest each sensor feels +1 g along the wing normal; the tare folds that into the offset
    (as well as the drift since the static calibration), so the loop sees the dynamic
    acceleration only: zero at rest, in/s^2 about it.
    """
    v = np.asarray(volts_still, dtype=float)
    if v.ndim != 2 or v.shape[1] != N_CHANNELS or len(v) < 1:
        raise ValueError(f"tare needs a still record of shape (n >= 1, {N_CHANNELS}) in V, got {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError("tare: the still record has non-finite samples")
    return AccelCalibration(gain_v_per_g=calibration.gain_v_per_g.copy(), offset_v=v.mean(axis=0))
