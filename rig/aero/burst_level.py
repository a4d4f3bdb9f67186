"""How hard the flutter margin's open-loop runs excite the article: as far above the bearing
friction as the hardware allows.

The armatures' bearing friction (0.005 N Coulomb per armature, ``rig.hardware.actuators``) makes a
small free decay non-exponential: the identified damping of the watched root depends on the
burst's level (README, The article in air). The test engineer's remedy, chosen before measuring:
in the runs the Zimmerman-Weissenburger margin uses (open loop, truth, at or below 0.9 V_f, where
``rig.aero.wind_tunnel`` adds the partner's burst) each burst, the partner's and then the watched
root's, gets the largest amplitude within the actuators' calibrated range (the thesis calibrated
0.5-5 V) whose response, predicted by the pre-test model, keeps every armature within
``STROKE_FRACTION`` of its half-stroke and every accelerometer within ``ACCEL_FRACTION`` of its
range (the DAQ's +/-10 V is never reached at 5 V). The prediction: the p-method's state space at
the run's speed (``rig.aero.suppression.aeroelastic_ss``, every stinger's force as input), held
over each 2 ms sample, driven by the gust forces that the nominal drive chain (deadzone, gain,
current clamp: ``actuators.NOMINAL``) makes of the whole run's drive from rest; the armature
excursion is its stinger attachment's vertical displacement (the stinger's compression, under
30 um at 6 N on 2e5 N/m, is neglected).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg as sla

from rig.hardware import actuators
from rig.hardware.accelerometers import RANGE_G
from rig.model.article import STINGERS

# The thesis's calibration stand drove the voice coils with sines of 0.5, 1.0, ... 5.0 V: the
# force per volt is known there and nowhere else (the loop's lookup is that curve).
CALIBRATED_V = (0.5, 5.0)
# Half the half-stroke, decided before any run: a factor of two on the pre-test model's peak for
# what the model does not know (the units' spread of gain and deadzone, the twin's roots against
# the p-method's, a real article's damping below the prediction), with the interlock's end stop
# (the full half-stroke, rig.experiment.Interlock) and a voice coil's force constant, which
# falls off toward its stroke's ends, kept out of reach.
STROKE_FRACTION = 0.5
# The same factor on the ADXL203's +/-1.7 g (rig.hardware.accelerometers.RANGE_G).
ACCEL_FRACTION = 0.5
VOLT_STEP = 0.01  # the amplitude is rounded down to this (V)
IN_S2_PER_G = 386.0886
GUSTS = (STINGERS.index("gust_left"), STINGERS.index("gust_right"))


class ExcitationLimitError(ValueError):
    """Even the calibrated range's lowest amplitude is predicted to exceed the rig's limits."""


def drive_force(volts: np.ndarray) -> np.ndarray:
    """The nominal drive chain's coil force (N) for drive volts (any shape): gain above the
    deadzone, clamped at the current limit (``actuators.NOMINAL``; the 800 Hz current loop is
    neglected at these frequencies)."""
    u = actuators.NOMINAL
    v = np.asarray(volts, dtype=float)
    f = u["amplifier_gain_a_per_v"] * u["force_constant_n_per_a"] * np.maximum(np.abs(v) - u["deadzone_v"], 0.0)
    return np.sign(v) * np.minimum(f, u["current_limit_a"] * u["force_constant_n_per_a"])


class Predictor:
    """The pre-test model's response to stinger forces at one speed: ``peaks(volts)`` -> (largest
    armature excursion, m; largest accelerometer magnitude, g) over a gust-pair drive from rest;
    ``excursions(forces)`` -> the armatures' excursions (n, 4), m, for forces (n, len(stingers)), N,
    on ``stingers`` (indices into STINGERS; default the gusts), each held over its sample.
    ``em``: the configuration's ``rig.aero.emulation.EmulationModel``; ``rate_hz``: the DAQ's."""

    def __init__(self, em, speed: float, density: float, rate_hz: float = 500.0, stingers=GUSTS):
        from rig.aero import suppression

        P = suppression.aeroelastic_ss(em, speed, density, stingers=range(len(STINGERS)))
        A, B = np.asarray(P.A), np.asarray(P.B)[:, list(stingers)]
        n, k = B.shape
        big = sla.expm(np.block([[A, B], [np.zeros((k, n + k))]]) / rate_hz)
        self.Ad, self.Bd = big[:n, :n], big[:n, n:]
        m = em.tm.basis.m
        self.Cz = np.zeros((len(STINGERS), n))
        self.Cz[:, :m] = em.Bh.T
        self.Ca, self.Da = np.asarray(P.C), np.asarray(P.D)[:, list(stingers)]

    def states(self, forces: np.ndarray) -> np.ndarray:
        """The state (n, states) at each sample from rest, the force (n, k) N held over it."""
        x = np.zeros(self.Ad.shape[0])
        X = np.empty((len(forces), len(x)))
        for i, fi in enumerate(np.asarray(forces, float)):
            X[i] = x
            x = self.Ad @ x + self.Bd @ fi
        return X

    def excursions(self, forces: np.ndarray) -> np.ndarray:
        return self.states(forces) @ self.Cz.T

    def peaks(self, volts: np.ndarray) -> tuple[float, float]:
        f = drive_force(volts)
        X = self.states(f)
        z = np.abs(X @ self.Cz.T).max()
        a = np.abs(X @ self.Ca.T + f @ self.Da.T).max() / IN_S2_PER_G
        return float(z), float(a)


def largest_amplitude(predictor: Predictor, fixed: np.ndarray, unit: np.ndarray, half_stroke_m: float) -> tuple[float, float, float]:
    """The largest amplitude V (V) in ``CALIBRATED_V``, rounded down to ``VOLT_STEP``, for which the
    drive ``fixed + V unit`` (both (n, 2) gust volts over the whole run; ``unit`` a unit-amplitude
    burst) keeps the predicted peaks within ``STROKE_FRACTION`` x ``half_stroke_m`` and
    ``ACCEL_FRACTION`` x the accelerometers' range. Returns (V, peak excursion m, peak g) at V."""
    lo, hi = CALIBRATED_V
    zmax, amax = STROKE_FRACTION * half_stroke_m, ACCEL_FRACTION * RANGE_G

    def ok(v):
        z, a = predictor.peaks(fixed + v * unit)
        return z <= zmax and a <= amax

    if not ok(lo):
        z, a = predictor.peaks(fixed + lo * unit)
        raise ExcitationLimitError(f"burst at {lo} V: predicted {z * 1e3:.3g} mm armature excursion and {a:.3g} g, "
                                   f"over the limits {zmax * 1e3:.3g} mm and {amax:.3g} g")
    if not ok(hi):
        steps_lo, steps_hi = 0, int(round((hi - lo) / VOLT_STEP))
        while steps_hi - steps_lo > 1:  # ok at lo + steps_lo * step, not at lo + steps_hi * step
            mid = (steps_lo + steps_hi) // 2
            steps_lo, steps_hi = (mid, steps_hi) if ok(lo + mid * VOLT_STEP) else (steps_lo, mid)
        hi = lo + steps_lo * VOLT_STEP
    hi = round(math.floor(round(hi / VOLT_STEP, 6)) * VOLT_STEP, 6)
    z, a = predictor.peaks(fixed + hi * unit)
    return float(hi), z, a
