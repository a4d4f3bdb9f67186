"""Filters and weights of the thesis's designs (Callahan 2019, section 7; rig/data/reference.json)."""

from __future__ import annotations

import control
import numpy as np

from rig.reference import reference


def _tf(entry: dict) -> control.TransferFunction:
    return control.tf(entry["num"], entry["den"])


def washout() -> control.TransferFunction:
    """s / (s + 1) on every measurement: blocks the accelerometers' offset and drift."""
    return _tf(reference()["controllers"]["washout"])


def rolloff(corner_rad_s: float) -> control.TransferFunction:
    """a / (s + a): the high-frequency roll-off of LQGF (40), LQF (140) and HinfLFT (180 rad/s)."""
    if not corner_rad_s > 0:
        raise ValueError(f"roll-off corner {corner_rad_s!r} rad/s must be positive")
    return control.tf([corner_rad_s], [1.0, corner_rad_s])


def ms_weights() -> dict[str, control.TransferFunction]:
    """W0 (input shaping of the output disturbance) and W2 (control effort) of the MS design; W1 = I."""
    ms = reference()["controllers"]["ms_2mode"]
    return {"W0": _tf(ms["W0"]), "W2": _tf(ms["W2"])}


def lqg_2mode_weights() -> dict[str, np.ndarray | float]:
    c = reference()["controllers"]["lqg_2mode"]
    return {"Q": np.diag(c["Q_diag"]).astype(float), "R": np.diag(c["R_diag"]).astype(float), "W": float(c["W_scale"])}


def diagonal(tf: control.TransferFunction, n: int) -> control.StateSpace:
    """tf * I(n) as a minimal state space (n copies, one per channel)."""
    return control.append(*[control.ss(tf)] * n)
