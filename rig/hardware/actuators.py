"""The stingers' electrical drive: DAQ output -> Copley 412CE amplifier -> Moticont voice coil.

Each of the four stingers is a Moticont SDLM-025-095-01-05 linear voice coil driven by a Copley
412CE DC brush amplifier in current mode. The chain from a DAQ sample (V) to the coil force (N):

    quantise (16 bit, +/-10 V) -> deadzone (V) -> gain (A/V) -> current limit (A)
      -> first-order current loop (bandwidth, Hz) -> force constant (N/A)

Stiction of the coil's bearing is mechanical, so it lives in MuJoCo as joint frictionloss on the
armature (``apply_stiction``). Datasheet-like nominal values (assumed: the thesis publishes only
"about 1 lbf at a few volts" and the deadzone) are in ``NOMINAL``; each unit differs slightly,
seeded. The lookup the loop uses (force wanted -> volts) is an ``ActuatorCalibration``, from the
calibration stand (rig/stand.py) or, failing that, the analytic ``ActuatorCalibration.nominal``.
"""

from __future__ import annotations

import bisect
import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Iterable, Mapping

import mujoco
import numpy as np
from scipy.signal import lfilter

from rig.model.article import STINGERS
from rig.hardware.daq import RANGE_V, quantize
from rig.io import atomic_write_text


@dataclass(frozen=True)
class VoiceCoilUnit:
    """One stinger's amplifier and voice coil.

    name: the stinger (rig.model.article.STINGERS); amplifier_gain_a_per_v: current command per input
    volt (A/V); current_limit_a: the amplifier's current clamp (A, peak); bandwidth_hz: -3 dB
    frequency of the first-order current loop (Hz); force_constant_n_per_a: coil force per amp
    (N/A); deadzone_v: input band around 0 V that gives no current (V); stiction_n: bearing
    breakaway friction of the armature (N), applied as MuJoCo frictionloss.
    """

    name: str
    amplifier_gain_a_per_v: float
    current_limit_a: float
    bandwidth_hz: float
    force_constant_n_per_a: float
    deadzone_v: float
    stiction_n: float

    @property
    def gain_n_per_v(self) -> float:
        """Small-signal force per volt above the deadzone (N/V)."""
        return self.amplifier_gain_a_per_v * self.force_constant_n_per_a


# Assumed datasheet-like values: 1 N/V above a 0.25 V deadzone gives 4.75 N (1.07 lbf) at 5 V;
# the 3 A clamp caps the force at 6 N (reached near 6.25 V, above the calibrated range).
# The thesis's "deadzone / stiction near zero drive" was seen on the stand as a voltage threshold:
# that is the deadzone. The bearing's own friction is bounded by Table A's damping instead: the
# four armatures ride on the wings, and at the test levels the accelerometers allow Coulomb
# friction adds to the measured damping of the lightly damped modes (0.15 N per unit, an earlier
# rig version, doubled the second bending modes' 2 %; 0.01 N still added up to 15 %), damping the
# thesis measured at 2 % with the actuators attached. An unsealed ball bushing on a vertical axis
# carries almost no side load (the coil's weight acts along it): 0.005 N is assumed.
NOMINAL = dict(amplifier_gain_a_per_v=0.5, current_limit_a=3.0, bandwidth_hz=800.0,
               force_constant_n_per_a=2.0, deadzone_v=0.25, stiction_n=0.005)
# Unit-to-unit spread (relative standard deviation): a few percent on the electrical constants,
# more on the deadzone and friction, which depend on assembly.
SPREAD = dict(amplifier_gain_a_per_v=0.03, current_limit_a=0.03, bandwidth_hz=0.05,
              force_constant_n_per_a=0.03, deadzone_v=0.10, stiction_n=0.10)


def make_units(seed: int = 0) -> dict[str, VoiceCoilUnit]:
    """The four units in STINGERS order, each parameter nominal x (1 + spread N(0,1)), seeded.

    Draws are clipped at 2.5 standard deviations so that no unit is implausibly far off.
    The same seed always gives the same units (the rig's hardware is seed 0 by default).
    """
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), 0xC011]))
    units = {}
    for name in STINGERS:
        z = np.clip(rng.standard_normal(len(NOMINAL)), -2.5, 2.5)
        vals = {k: float(NOMINAL[k] * (1 + SPREAD[k] * zi)) for k, zi in zip(NOMINAL, z)}
        units[name] = VoiceCoilUnit(name=name, **vals)
    return units


def unit_list(units: Mapping[str, VoiceCoilUnit] | Iterable[VoiceCoilUnit]) -> list[VoiceCoilUnit]:
    out = list(units.values()) if isinstance(units, Mapping) else list(units)
    if not out or not all(isinstance(u, VoiceCoilUnit) for u in out):
        raise TypeError("expected VoiceCoilUnit objects (as from make_units)")
    return out


def apply_stiction(model: mujoco.MjModel, units) -> None:
    """Set ``model.dof_frictionloss`` (N) of each ``<stinger>_armature`` joint to its unit's stiction."""
    for u in unit_list(units):
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"{u.name}_armature")
        if jid < 0:
            raise KeyError(f"the model has no joint {u.name}_armature for unit {u.name!r}")
        model.dof_frictionloss[model.jnt_dofadr[jid]] = u.stiction_n


def interval_mean_weight(bandwidth_hz, dt: float):
    """g = (1 - exp(-w dt)) / (w dt): the weight of a sample's starting current in the mean current of
    the first-order loop's exponential approach over that sample (w = 2 pi bandwidth_hz)."""
    wdt = 2 * np.pi * np.asarray(bandwidth_hz, dtype=float) * dt
    return -np.expm1(-wdt) / wdt


class DriveChain:
    """Volts on the analog outputs -> coil forces (N), for n units (4 on the rig).

    ``step`` takes the volts the DAQ holds over the next ``dt`` seconds (zero-order hold) and
    returns the coil force averaged over that interval: the constant force that delivers the
    same impulse as the amplifier's exponential current response (exact for the first-order
    loop). Call it once per DAQ sample with dt = 1/500 s and hold the force over the physics
    substeps (as the calibration stand does, so the lookup matches), or once per physics step
    with the held volts for the exact waveform; the two differ only above about 50 Hz.
    Out-of-range volts are clipped by the converter as on the card (``clipped`` says which);
    refuse them beforehand with ``rig.hardware.daq.check_drive``.
    """

    def __init__(self, units, dt: float):
        if not dt > 0:
            raise ValueError(f"DriveChain time step {dt!r} s must be positive")
        self.units = unit_list(units)
        self.names = tuple(u.name for u in self.units)
        self.dt = float(dt)
        p = lambda k: np.array([getattr(u, k) for u in self.units], dtype=float)  # noqa: E731
        self.gain, self.limit, self.kf, self.deadzone = p("amplifier_gain_a_per_v"), p("current_limit_a"), p("force_constant_n_per_a"), p("deadzone_v")
        wdt = 2 * np.pi * p("bandwidth_hz") * self.dt
        self._a = np.exp(-wdt)             # current-loop decay over one interval
        self._g = interval_mean_weight(p("bandwidth_hz"), self.dt)  # weight of the starting current in the interval mean
        self.reset()

    def reset(self) -> None:
        """Amplifiers off: zero current, nothing clipped."""
        self.current_a = np.zeros(len(self.units))
        self.clipped = np.zeros(len(self.units), dtype=bool)

    def command_a(self, volts) -> np.ndarray:
        """The amplifier's current command (A) for DAQ volts (..., n): quantise, deadzone, gain, clamp."""
        v = np.asarray(volts, dtype=float)
        if v.shape[-1:] != (len(self.units),):
            raise ValueError(f"expected volts for {len(self.units)} actuators {self.names}, got shape {v.shape}")
        q = quantize(v)
        self.clipped = np.abs(v) > RANGE_V if v.ndim == 1 else np.any(np.abs(v) > RANGE_V, axis=0)
        live = np.sign(q) * np.maximum(np.abs(q) - self.deadzone, 0.0)
        return np.clip(self.gain * live, -self.limit, self.limit)

    def step(self, volts) -> np.ndarray:
        """Coil forces (N, positive up), shape (n,), for the volts (n,) held over the next dt."""
        i_ref = self.command_a(volts)
        mean = i_ref + (self.current_a - i_ref) * self._g
        self.current_a = i_ref + (self.current_a - i_ref) * self._a
        return self.kf * mean

    def run(self, volts) -> np.ndarray:
        """Forces (N), shape (m, n), for m held samples (m, n): the same as m calls to ``step``."""
        i_ref = self.command_a(np.atleast_2d(volts))
        out = np.empty_like(i_ref)
        for j in range(i_ref.shape[1]):
            a, g, c0 = self._a[j], self._g[j], self.current_a[j]
            # current at the end of each interval: e[k] = a e[k-1] + (1 - a) u[k], e[-1] = c0
            end, _ = lfilter([1 - a], [1.0, -a], i_ref[:, j], zi=[a * c0])
            start = np.concatenate([[c0], end[:-1]])
            out[:, j] = i_ref[:, j] + (start - i_ref[:, j]) * g
            self.current_a[j] = end[-1]
        return out * self.kf

    def stepper(self) -> "DriveStepper":
        """``step`` for the per-sample loop, starting from the chain's present current."""
        return DriveStepper(self)


class DriveStepper:
    """``DriveChain.step`` for volts the DAQ has already quantised (n,): deadzone, gain, current
    clamp, current loop, without the per-call checks that dominate at 4-element sizes (the
    tests hold the two equal). It carries its own current; the chain is left untouched."""

    def __init__(self, chain: DriveChain):
        self.gain, self.limit, self.kf, self.dz = chain.gain, chain.limit, chain.kf, chain.deadzone
        self.a, self.g = chain._a, chain._g
        self.current = np.array(chain.current_a, dtype=float).tolist()
        self._units = list(zip(*(np.asarray(v, dtype=float).tolist() for v in (self.gain, self.limit, self.kf, self.dz, self.a, self.g))))

    def step(self, q) -> list[float]:
        """Coil forces (4 floats) for the quantised volts q (4): on Python floats, the same IEEE
        operations as ``DriveChain.step``."""
        forces, current = [], []
        for v, c, (gain, limit, kf, dz, a, g) in zip(q, self.current, self._units):
            live = abs(v) - dz
            live = (1.0 if v > 0 else -1.0 if v < 0 else 0.0) * (live if live > 0.0 else 0.0)
            i_ref = gain * live
            i_ref = -limit if i_ref < -limit else limit if i_ref > limit else i_ref  # min/max calls cost twice this
            d = c - i_ref
            current.append(i_ref + d * a)
            forces.append(kf * (i_ref + d * g))
        self.current = current
        return forces


def deadzone_describing_gain(amplitude_v: np.ndarray, deadzone_v: float) -> np.ndarray:
    """Fundamental-amplitude ratio of a sine of ``amplitude_v`` (V) through a deadzone (1).

    N(A) = 1 - (2/pi) (asin(d/A) + (d/A) sqrt(1 - (d/A)^2)) for A > d, else 0.
    """
    a = np.asarray(amplitude_v, dtype=float)
    r = np.clip(np.divide(deadzone_v, a, out=np.ones_like(a), where=a > 0), 0.0, 1.0)
    return 1 - (2 / np.pi) * (np.arcsin(r) + r * np.sqrt(1 - r ** 2))


class ActuatorCalibration:
    """Voltage <-> force-amplitude curves, one per actuator, on a common voltage grid.

    ``volts`` (k,) is increasing and starts at 0 V; ``forces_n`` (n, k) is the force amplitude
    (N) at each grid voltage, strictly increasing and 0 at 0 V (the stand tares the load cell,
    so no drive means no force). Between grid points the curves are linear; beyond the last
    point they continue the last segment's slope; both directions are odd-symmetric
    (negative volts give negative force). ``force_to_volts`` is the lookup the loop uses.
    """

    FORMAT = "ironbird-actuator-calibration"

    def __init__(self, names, volts, forces_n, meta: dict | None = None):
        self.names = tuple(names)
        self.volts = np.asarray(volts, dtype=float)
        self.forces_n = np.atleast_2d(np.asarray(forces_n, dtype=float))
        self.meta = dict(meta or {})
        k = len(self.volts)
        if self.forces_n.shape != (len(self.names), k) or k < 2:
            raise ValueError(f"calibration: forces shape {self.forces_n.shape} does not match {len(self.names)} actuators x {k} grid volts (need at least 2)")
        if self.volts[0] != 0 or np.any(np.diff(self.volts) <= 0):
            raise ValueError(f"calibration: the voltage grid {self.volts.tolist()} must start at 0 V and increase")
        if np.any(self.forces_n[:, 0] != 0) or np.any(np.diff(self.forces_n, axis=1) <= 0):
            raise ValueError("calibration: each force curve must start at 0 N and increase strictly (invertible)")

    # -- construction -------------------------------------------------------------------
    @classmethod
    def from_curves(cls, names, amplitudes_v, forces_n, meta: dict | None = None) -> "ActuatorCalibration":
        """From measured force amplitudes (n, k) at drive amplitudes (k,) > 0 V: prepends the
        (0 V, 0 N) anchor and nudges any non-increasing point (noise at the smallest drives)
        just above its neighbour so the curve stays invertible."""
        amps = np.asarray(amplitudes_v, dtype=float)
        order = np.argsort(amps)
        f = np.atleast_2d(np.asarray(forces_n, dtype=float))[:, order]
        f = np.concatenate([np.zeros((f.shape[0], 1)), f], axis=1)
        for j in range(1, f.shape[1]):
            f[:, j] = np.maximum(f[:, j], f[:, j - 1] + 1e-6)
        return cls(names, np.concatenate([[0.0], amps[order]]), f, meta)

    @classmethod
    def nominal(cls, units, amplitudes_v=np.arange(1, 11) * 0.5) -> "ActuatorCalibration":
        """Analytic fallback from the unit parameters (no stand run): the fundamental force
        amplitude of a low-frequency sine through deadzone, gain and current clamp."""
        units = unit_list(units)
        amps = np.asarray(amplitudes_v, dtype=float)
        rows = []
        for u in units:
            f = u.gain_n_per_v * amps * deadzone_describing_gain(amps, u.deadzone_v)
            rows.append(np.minimum(f, u.current_limit_a * u.force_constant_n_per_a))
        meta = {"source": "nominal", "units": {u.name: asdict(u) for u in units}}
        return cls.from_curves([u.name for u in units], amps, np.array(rows), meta)

    # -- evaluation ---------------------------------------------------------------------
    def _check(self, x, what: str) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if x.shape[-1:] != (len(self.names),):
            raise ValueError(f"{what}: expected the last axis to hold {len(self.names)} actuators {self.names}, got shape {x.shape}")
        if not np.all(np.isfinite(x)):
            raise ValueError(f"{what}: non-finite value {x[~np.isfinite(x)].flat[0]!r}")
        return x

    @staticmethod
    def _interp(x: np.ndarray, xp: np.ndarray, fp: np.ndarray) -> np.ndarray:
        """Odd-symmetric linear interpolation, extended linearly beyond the last point."""
        ax = np.abs(x)
        y = np.interp(ax, xp, fp)
        slope = (fp[-1] - fp[-2]) / (xp[-1] - xp[-2])
        y = np.where(ax > xp[-1], fp[-1] + slope * (ax - xp[-1]), y)
        return np.sign(x) * y

    def volts_to_force(self, volts) -> np.ndarray:
        """Force amplitude (N) per actuator for drive amplitudes (V), shape (..., n)."""
        v = self._check(volts, "volts_to_force")
        return np.stack([self._interp(v[..., j], self.volts, self.forces_n[j]) for j in range(len(self.names))], axis=-1)

    def force_to_volts(self, forces_n) -> np.ndarray:
        """Drive (V) per actuator for wanted forces (N), shape (..., n), clipped to +/-10 V."""
        f = self._check(forces_n, "force_to_volts")
        v = np.stack([self._interp(f[..., j], self.forces_n[j], self.volts) for j in range(len(self.names))], axis=-1)
        return np.clip(v, -RANGE_V, RANGE_V)

    def pair_lookup(self, columns: tuple[int, int]) -> "PairLookup":
        """``force_to_volts`` for two actuators (the loop's aileron pair), sample by sample."""
        return PairLookup(self, columns)

    def deadzone_model(self, j: int) -> tuple[float, float]:
        """(deadzone V, gain N/V) of actuator ``j`` fitted to its amplitude curve: the sine's
        fundamental through a deadzone d and a gain k, F(A) = k A N(A, d) (``deadzone_describing_gain``),
        least squares over the grid points below the current clamp's knee (d by a grid, then
        bounded search; k in closed form for each d)."""
        A, F = self.volts[1:], self.forces_n[j, 1:]
        # The clamp bends the curve over; keep the points the straight part of the law still explains.
        keep = np.ones(len(A), dtype=bool)
        slope = np.diff(np.concatenate([[0.0], F])) / np.diff(np.concatenate([[0.0], A]))
        knee = np.flatnonzero(slope < 0.5 * slope.max())
        if len(knee) and knee[-1] >= np.argmax(slope):
            keep[knee[knee >= np.argmax(slope)][0]:] = False
        A, F = A[keep], F[keep]
        from scipy.optimize import minimize_scalar

        def fit(d: float) -> tuple[float, float]:
            x = A * deadzone_describing_gain(A, d)
            k = float(x @ F / (x @ x)) if x @ x > 0 else 0.0
            return float(np.sum((F - k * x) ** 2)), k

        grid = np.linspace(0.0, 0.95 * A[-1], 96)
        i = int(np.argmin([fit(d)[0] for d in grid]))
        lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
        d = float(minimize_scalar(lambda d: fit(d)[0], bounds=(lo, hi), method="bounded", options={"xatol": 1e-7}).x)
        return d, fit(d)[1]

    def deadzone_inverse(self, columns: tuple[int, int]) -> "DeadzoneInverse":
        """The instantaneous deadzone inverse for two actuators (``DeadzoneInverse``), from
        the deadzone and gain ``deadzone_model`` fits to their curves."""
        return DeadzoneInverse([self.deadzone_model(j) for j in columns])

    # -- files --------------------------------------------------------------------------
    def to_dict(self) -> dict:
        return {"format": self.FORMAT, "version": 1, "actuators": list(self.names), "volts": self.volts.tolist(),
                "force_amplitude_n": {n: self.forces_n[j].tolist() for j, n in enumerate(self.names)}, "meta": self.meta}

    def save(self, path: str | Path) -> None:
        """Write the curves as JSON, atomically."""
        atomic_write_text(path, json.dumps(self.to_dict(), indent=1) + "\n")

    @classmethod
    def load(cls, path: str | Path) -> "ActuatorCalibration":
        d = json.loads(Path(path).read_text())
        if d.get("format") != cls.FORMAT:
            raise ValueError(f"{path}: not an actuator calibration (format {d.get('format')!r}, expected {cls.FORMAT!r})")
        names = d["actuators"]
        return cls(names, d["volts"], [d["force_amplitude_n"][n] for n in names], d.get("meta"))

    def __repr__(self) -> str:
        top = ", ".join(f"{n} {f[-1]:.2f} N" for n, f in zip(self.names, self.forces_n))
        return f"ActuatorCalibration({self.meta.get('source', '?')}: {top} at {self.volts[-1]:g} V)"



class PairLookup:
    """``ActuatorCalibration.force_to_volts`` for two actuators: forces (2,) N -> volts (2,).

    The same odd-symmetric piecewise-linear curve, extended beyond its last point, clipped to
    +/-10 V; evaluated on Python floats (two scalars: cheaper than numpy per call)."""

    def __init__(self, cal: ActuatorCalibration, columns: tuple[int, int]):
        self.curves = []
        fp = [float(v) for v in cal.volts]
        for j in columns:
            xp = [float(f) for f in cal.forces_n[j]]
            self.curves.append((xp, fp, (fp[-1] - fp[-2]) / (xp[-1] - xp[-2])))

    def __call__(self, u: np.ndarray) -> tuple[float, float]:
        out = []
        for (xp, fp, slope), f in zip(self.curves, (float(u[0]), float(u[1]))):
            af = abs(f)
            i = bisect.bisect_right(xp, af)
            if i >= len(xp):
                v = fp[-1] + slope * (af - xp[-1])
            else:
                v = fp[i - 1] + (fp[i] - fp[i - 1]) * (af - xp[i - 1]) / (xp[i] - xp[i - 1])
            out.append(min(max(math.copysign(v, f) if af > 0 else 0.0, -RANGE_V), RANGE_V))
        return out[0], out[1]


class DeadzoneInverse:
    """Forces (2,) N -> volts (2,) through the classical deadzone inverse, sample by sample:
    v = sign(f) (d + |f| / k), 0 V for no force, clipped to +/-10 V (Tao and Kokotovic, "Adaptive
    control of plants with unknown dead-zones", IEEE TAC 39(1), 1994).

    ``ActuatorCalibration.force_to_volts`` inverts the curves of sine amplitudes, which is exact
    for a sine drive of known amplitude (the tests the curves come from) but not for a feedback
    command: a small or broadband command is scaled by the first grid segment's slope and then
    mostly lost in the deadzone. This inverse lifts every sample's command over the fitted
    deadzone instead, so the force follows the command down to zero (up to the fit's error).
    ``models``: (deadzone V, gain N/V) per actuator (``ActuatorCalibration.deadzone_model``)."""

    def __init__(self, models):
        self.models = [(float(d), float(k)) for d, k in models]
        for d, k in self.models:
            if not (math.isfinite(d) and d >= 0 and math.isfinite(k) and k > 0):
                raise ValueError(f"deadzone inverse: deadzone {d!r} V must be >= 0 and gain {k!r} N/V > 0")

    @staticmethod
    def _volts(d: float, k: float, f: float) -> float:
        v = math.copysign(d + abs(f) / k, f) if f != 0 else 0.0
        return -RANGE_V if v < -RANGE_V else RANGE_V if v > RANGE_V else v

    def __call__(self, u: np.ndarray) -> tuple[float, float]:
        (d0, k0), (d1, k1) = self.models
        return self._volts(d0, k0, float(u[0])), self._volts(d1, k1, float(u[1]))

    def superposed(self, volts: tuple[float, float], u) -> tuple[float, float]:
        """Volts (2,) that add the forces ``u`` (2,) N to what the drive ``volts`` (2,) V gives,
        on the same deadzone law: v = inverse(k dz(volts, d) + u). Inverting the command alone
        and adding its volts to a drive already out of the deadzone would add the deadzone's
        offset d as well (a force error k d, 0.25 V x the unit's gain, against commands of tenths
        of a newton); with no command the drive passes unchanged."""
        out = []
        for (d, k), v, f in zip(self.models, volts, (float(u[0]), float(u[1]))):
            drive = math.copysign(k * (abs(v) - d), v) if abs(v) > d else 0.0
            out.append(v if f == 0 else self._volts(d, k, drive + f))
        return out[0], out[1]
