"""The controller contract: what the DAQ loop needs of a controller, the discrete state-space
controller and its ``.npz`` file, the built-in test controllers, and the rig's refusal of a
controller that does not fit it (4 accelerometers in, the aileron pair out, 500 Hz)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Protocol

import numpy as np

from rig.experiment.errors import RigInputError
from rig.hardware import daq
from rig.hardware.daq import CONTROL_AO
from rig.model.article import ACCELEROMETERS


class Controller(Protocol):
    """What the loop needs of a controller: 4 measurements in (in/s^2), 2 outputs out (the
    aileron pair); or 4 outputs, one per stinger, with an attribute ``outputs = "all"``
    (``drives_all_stingers``)."""

    dt: float
    output_unit: str  # "N" (forces, converted by the actuator calibration) or "V"
    n_inputs: int
    n_outputs: int

    def reset(self) -> None: ...

    def step(self, y: np.ndarray) -> np.ndarray: ...


@dataclass
class DiscreteController:
    """x[k+1] = A x[k] + B y[k], u[k] = C x[k] + D y[k], sampled every ``dt`` s.

    y (4,): the accelerometers in in/s^2 (after the tare), u (2,): the aileron pair, in
    ``output_unit``: "N" (default: forces, turned into volts by the actuator calibration's
    inverse curves, as the thesis's loop did) or "V" (volts straight to the DAQ). Shapes: A (n, n),
    B (n, 4), C (2, n), D (2, 4); n may be 0 (a static gain).

    File form (``save`` / ``load``): an .npz with arrays A, B, C, D, dt and optional strings
    name and output_unit.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    dt: float
    name: str = "controller"
    output_unit: str = "N"
    x: np.ndarray = field(init=False, repr=False)
    _M: np.ndarray = field(init=False, repr=False)
    _v: np.ndarray = field(init=False, repr=False)
    _z: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.A, self.B, self.C, self.D = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (self.A, self.B, self.C, self.D))
        n = self.A.shape[0] if self.A.size else 0
        if self.A.size == 0:
            self.A = np.zeros((0, 0))
            self.B = self.B.reshape(0, self.D.shape[1])
            self.C = self.C.reshape(self.D.shape[0], 0)
        where = f"controller {self.name!r}"
        if self.A.shape != (n, n) or self.B.shape[0] != n or self.C.shape[1] != n or self.D.shape != (self.C.shape[0], self.B.shape[1]):
            raise RigInputError(f"{where}: inconsistent state-space sizes A {self.A.shape}, B {self.B.shape}, C {self.C.shape}, D {self.D.shape}")
        if not all(np.all(np.isfinite(m)) for m in (self.A, self.B, self.C, self.D)):
            raise RigInputError(f"{where}: non-finite entries in A, B, C or D")
        if not (math.isfinite(self.dt) and self.dt > 0):
            raise RigInputError(f"{where}: sample time dt = {self.dt!r} s must be positive")
        if self.output_unit not in ("N", "V"):
            raise RigInputError(f"{where}: output_unit {self.output_unit!r}, expected 'N' or 'V'")
        self.dt = float(self.dt)
        self._M = np.block([[self.C, self.D], [self.A, self.B]])  # the matrices are fixed from here on
        # The step's buffers, allocated once: _v = [x; y] (x a view of it), _z = [u; x+].
        self._v, self._z = np.zeros(n + self.B.shape[1]), np.zeros(self.C.shape[0] + n)
        self.x = self._v[:n]

    @property
    def n_states(self) -> int:
        return self.A.shape[0]

    @property
    def n_inputs(self) -> int:
        return self.B.shape[1]

    @property
    def n_outputs(self) -> int:
        return self.C.shape[0]

    def reset(self) -> None:
        self.x[:] = 0.0

    def step(self, y: np.ndarray) -> np.ndarray:
        """u[k] (2,) for y[k] (4,); advances the state (``x``, updated in place). One stacked
        product into the preallocated buffer: [u; x+] = M [x; y]."""
        v, z, n = self._v, self._z, len(self.x)
        v[n:] = y
        np.dot(self._M, v, out=z)
        v[:n] = z[len(z) - n:]
        return z[:len(z) - n].copy()

    def spectral_radius(self) -> float:
        return float(np.max(np.abs(np.linalg.eigvals(self.A)))) if self.n_states else 0.0

    def save(self, path: str | Path) -> Path:
        from rig.io import atomic_path

        path = Path(path)
        with atomic_path(path) as tmp:
            with open(tmp, "wb") as fh:  # a file handle: np.savez would append .npz to the name
                np.savez(fh, A=self.A, B=self.B, C=self.C, D=self.D, dt=self.dt, name=self.name, output_unit=self.output_unit)
        return path

    @classmethod
    def load(cls, path: str | Path) -> "DiscreteController":
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as z:
                missing = {"A", "B", "C", "D", "dt"} - set(z.files)
                if missing:
                    raise RigInputError(f"controller file {path}: missing arrays {', '.join(sorted(missing))} (needs A, B, C, D, dt)")
                return cls(z["A"], z["B"], z["C"], z["D"], float(z["dt"]),
                           name=str(z["name"]) if "name" in z.files else path.stem,
                           output_unit=str(z["output_unit"]) if "output_unit" in z.files else "N")
        except FileNotFoundError:
            raise RigInputError(f"controller file not found: {path}") from None
        except (OSError, ValueError) as exc:
            if isinstance(exc, RigInputError):
                raise
            raise RigInputError(f"controller file {path}: not a readable .npz ({exc})") from None


def demo_velocity_feedback(gain_n_per_in_s: float = 0.5, corner_hz: float = 1.0, dt: float = 1 / daq.SAMPLE_RATE_HZ) -> DiscreteController:
    """A test controller: each aileron pushes against its wing's trailing-edge tip velocity.

    The velocity (in/s) is the trailing-edge accelerometer (2 on the left wing, 4 on the right,
    the nearest to the aileron stinger) through a leaky integrator 1 / (s + a),
    a = 2 pi corner_hz (a pure integrator would wind up on the sensors' drift), discretised with
    a zero-order hold; u = -gain v (N). It is no design, only a known, stable loop that
    exercises the rig: it damps the first bending and the torsion modes, and it does not help
    the second bending pair (the aileron stingers sit near that pair's node line).
    """
    a = 2 * np.pi * corner_hz
    phi = math.exp(-a * dt)
    A = phi * np.eye(2)
    B = (1 - phi) / a * np.array([[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    C = -gain_n_per_in_s * np.eye(2)
    return DiscreteController(A, B, C, np.zeros((2, 4)), dt, name="demo-velocity-feedback", output_unit="N")


def random_stable_controller(n_states: int = 10, seed: int = 0, radius: float = 0.98, gain: float = 1e-3,
                             dt: float = 1 / daq.SAMPLE_RATE_HZ) -> DiscreteController:
    """A random stable controller (4 in, 2 out, ``n_states`` states, poles inside |z| <= radius),
    with small gains so it perturbs the loop without destabilising it: the benchmark's load."""
    rng = np.random.default_rng(seed)
    Q, _ = np.linalg.qr(rng.standard_normal((n_states, n_states)))
    A = Q @ np.diag(rng.uniform(-radius, radius, n_states)) @ Q.T
    return DiscreteController(A, gain * rng.standard_normal((n_states, 4)), gain * rng.standard_normal((2, n_states)),
                              np.zeros((2, 4)), dt, name=f"random-{n_states}-state", output_unit="N")


BUILTIN_CONTROLLERS: dict[str, Callable[[], DiscreteController | None]] = {
    "none": lambda: None,
    "demo-velocity-feedback": demo_velocity_feedback,
}


def load_controller(name_or_path: str | None) -> DiscreteController | None:
    """A built-in name (``none``, ``demo-velocity-feedback``) or an .npz file; None: open loop."""
    if name_or_path is None or name_or_path in BUILTIN_CONTROLLERS:
        return BUILTIN_CONTROLLERS[name_or_path or "none"]()
    path = Path(name_or_path)
    if path.suffix != ".npz" and not path.exists():
        raise RigInputError(f"unknown controller {name_or_path!r}: expected one of {', '.join(BUILTIN_CONTROLLERS)} or an .npz file (A, B, C, D, dt)")
    return DiscreteController.load(path)


def drives_all_stingers(controller) -> bool:
    """Whether ``controller`` commands all four stingers (``outputs = "all"``, 4 outputs in the
    AO order gust_left, aileron_left, gust_right, aileron_right) instead of the aileron pair
    (the default, ``outputs`` absent or ``"aileron"``): an emulator of distributed loads, such as
    the dry wind tunnel's (``rig.aero.emulation``). Its gust commands ride on the disturbance's
    drive (``rig.hardware.actuators.DeadzoneInverse.superposed``)."""
    return getattr(controller, "outputs", "aileron") == "all"


def check_controller(controller, rate_hz: float = daq.SAMPLE_RATE_HZ) -> None:
    """Refuse a controller whose sizes or sample time do not fit the rig (4 in, 2 out, 500 Hz;
    4 out for one with ``outputs = "all"``)."""
    name = getattr(controller, "name", type(controller).__name__)
    n_in, n_out = getattr(controller, "n_inputs", None), getattr(controller, "n_outputs", None)
    outputs = getattr(controller, "outputs", "aileron")
    if outputs not in ("aileron", "all"):
        raise RigInputError(f"controller {name!r}: outputs {outputs!r}, expected 'aileron' (the pair) or 'all' (the four stingers)")
    n_ao = 4 if outputs == "all" else len(CONTROL_AO)
    if (n_in, n_out) != (len(ACCELEROMETERS), n_ao):
        raise RigInputError(f"controller {name!r} has {n_in} inputs and {n_out} outputs; the rig has "
                            f"{len(ACCELEROMETERS)} accelerometers in and {n_ao} "
                            + ("stingers" if outputs == "all" else "aileron actuators") + " out")
    if not math.isclose(controller.dt, 1 / rate_hz, rel_tol=1e-6):
        raise RigInputError(f"controller {name!r} is sampled every {controller.dt!r} s; the rig runs at {rate_hz:g} Hz (dt = {1 / rate_hz:g} s)")
    if getattr(controller, "output_unit", "N") not in ("N", "V"):
        raise RigInputError(f"controller {name!r}: output_unit {controller.output_unit!r}, expected 'N' or 'V'")
