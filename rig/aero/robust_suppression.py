"""FS-Hinf: the H-infinity suppression law designed at the sandbag family's worst member.

The family is the thesis's modal delta (``rig.aero.robust_flutter.perturbed``: each uncertain
mode's frequency w_k (1 + U_k delta), K -> S K S, the damping ratios kept) with one repeated real
delta over the range the U fit spans: ``rig.analysis.lft.uncertainty_coefficients`` defines
delta = tau / tau_max, so the bare article is delta = 0 and the heaviest loading fitted delta = 1
(bags only add mass: delta < 0 is no loading of the rig). ``FAMILY`` samples that range.

Why not the small-gain (complex mu) guarantee the nominal design's delta channel aims at: the
perturbation is a real stiffness change, and on a lightly damped mode that the ailerons barely
move a complex delta of size zeta_k / |U_k| already puts a pole on the unit circle, where no real
frequency shift can (a stable isolated mode stays stable at any frequency): with the second
bending modes left alone by the 3 Hz roll-off (there against spillover) the closed loop's spectral
radius on the delta channels stays above 1 (the README's figures), a floor no D-scaling lowers,
while the real family is stabilisable. With one real scalar the
structured singular value is the destabilising delta itself, found exactly by evaluating the
family: the law is designed on the member that grows fastest at the design speed (the open loop's
worst case, ``worst_member``), the synthesis, weights and delta channel being ``suppression.hinf``'s,
and offered only if the closed loop is stable at every member of ``FAMILY`` (``family_growth``):
otherwise ``DesignLimitError``, as for a speed with no admissible controller.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from rig.aero import emulation, robust_flutter, suppression

FAMILY = np.linspace(0.0, 1.0, 11)  # delta: the bare article to the heaviest loading the U fit spans


def with_basis(em: emulation.EmulationModel, basis) -> emulation.EmulationModel:
    """``em`` with its structure replaced by ``basis`` (``ModalBasis`` on the same mode shapes)."""
    return dataclasses.replace(em, tm=dataclasses.replace(em.tm, basis=basis))


def member(em: emulation.EmulationModel, U: dict[str, float], delta: float) -> emulation.EmulationModel:
    """The configuration's model with its basis the family member at ``delta`` (the margin's family)."""
    return with_basis(em, robust_flutter.perturbed(em.tm.basis, U, delta))


def open_loop_growth(em: emulation.EmulationModel, speed: float, density: float) -> float:
    """The largest growth rate (1/s) of the rig's sampled open loop at ``speed`` (m/s)."""
    return suppression.growth(suppression._continuous(np.linalg.eigvals(suppression.sampled_plant(em, speed, density).A)))[0]


def worst_member(em: emulation.EmulationModel, speed: float, density: float, U: dict[str, float], deltas=FAMILY) -> float:
    """The delta of ``deltas`` whose open loop grows fastest at ``speed`` (the first of equals)."""
    g = [open_loop_growth(member(em, U, d), speed, density) for d in deltas]
    return float(np.asarray(deltas)[int(np.argmax(g))])


def family_growth(em: emulation.EmulationModel, speed: float, density: float, controller, U: dict[str, float],
                  deltas=FAMILY) -> np.ndarray:
    """(len(deltas),) the closed loop's largest growth rate (1/s) in the rig's sampled loop at each member."""
    return np.array([suppression.growth(suppression.closed_loop_poles(member(em, U, d), speed, density, controller))[0]
                     for d in deltas])


@dataclass(frozen=True)
class RobustDesign:
    """One FS-Hinf design: ``gamma`` (the central controller's), the design member ``delta``,
    ``deltas`` the family checked and ``growth`` (1/s) its closed loop's at each."""

    gamma: float
    delta: float
    deltas: np.ndarray
    growth: np.ndarray


def hinf_worst_case(em: emulation.EmulationModel, speed: float, density: float, U: dict[str, float] | None = None, *,
                    deltas=FAMILY, name: str = "FS-Hinf"):
    """The FS-Hinf law at ``speed`` (m/s) on ``em`` (the nominal configuration's model): (a
    ``DiscreteController`` as ``suppression.hinf``'s, ``RobustDesign``). ``U`` {mode: U} (default
    ``suppression.design_U()``). Raises ``DesignLimitError`` when no admissible controller exists
    at the worst member or the closed loop grows at a member of ``deltas``."""
    U = suppression.design_U() if U is None else U
    d = worst_member(em, speed, density, U, deltas)
    law, gamma = suppression.hinf(member(em, U, d), float(speed), density, U, name=name)
    g = family_growth(em, speed, density, law, U, deltas)
    if np.max(g) >= 0:
        bad = float(np.asarray(deltas)[int(np.argmax(g))])
        raise suppression.DesignLimitError(f"{name} at {speed:g} m/s: the design at delta = {d:g} grows at "
                                           f"{np.max(g):+.3g} 1/s at the family's member delta = {bad:g}: not robustly stabilising")
    return law, RobustDesign(float(gamma), d, np.asarray(deltas, dtype=float), g)
