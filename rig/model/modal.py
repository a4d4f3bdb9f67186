"""Normal modes of the suspended article and their automatic classification by shape.

The six table modes (Callahan 2019, Table A) are found by what they look like, not by index:
an elastic mode is a *wing* mode when most of its strain energy sits in the wing joints;
*torsion* when the wings' torsion joints hold more strain energy than their bending joints;
*symmetric* when the two wing tips move alike (correlation of the four tip displacements,
mirrored); *second bending* when the bending curvature changes sign along the span.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import scipy.linalg

from rig.model.article import ACCEL_SITES, ACCELEROMETERS, SIDES, SUSPENSION_JOINTS
from rig.model.reference import MODE_NAMES

RIGID_BODY_LIMIT_HZ = 2.0  # suspension modes lie below this; the first elastic mode above 4 Hz


@dataclass(frozen=True)
class ModeShape:
    frequency_hz: float
    shape: np.ndarray  # (nv,) mass-normalised
    tip_displacement: np.ndarray  # (4,) vertical displacement at the accelerometer sites, ACCELEROMETERS order
    wing_energy_fraction: float
    torsion_fraction: float  # of the wing strain energy
    symmetry: float  # +1 symmetric, -1 antisymmetric
    bending_sign_changes: int

    @property
    def kind(self) -> str:
        return "torsion" if self.torsion_fraction > 0.5 else "bending"


@dataclass(frozen=True)
class Modes:
    frequencies_hz: np.ndarray  # all modes, ascending
    shapes: np.ndarray  # (nv, nv) mass-normalised columns
    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    described: list[ModeShape]  # the elastic modes below the cut-off, ascending
    table: dict[str, int]  # table-mode name -> index into frequencies_hz


def _joint_groups(model: mujoco.MjModel) -> dict[str, np.ndarray]:
    groups: dict[str, list[int]] = {f"wing_{s}_{k}": [] for s in SIDES for k in ("bending", "torsion")}
    groups["fuselage"] = []
    for j in range(model.njnt):
        name = model.joint(j).name
        dof = model.jnt_dofadr[j]
        for s in SIDES:
            for k in ("bending", "torsion"):
                if name.startswith(f"wing_{s}_") and name.endswith(f"_{k}"):
                    groups[f"wing_{s}_{k}"].append(dof)
        if name.startswith("fuselage_"):
            groups["fuselage"].append(dof)
    return {k: np.array(v, dtype=int) for k, v in groups.items()}


def elastic_dofs(model: mujoco.MjModel) -> np.ndarray:
    """The structure's elastic dofs (wing bending and torsion, fuselage), sorted."""
    return np.sort(np.concatenate(list(_joint_groups(model).values())))


def site_vertical_jacobian(model: mujoco.MjModel, qpos: np.ndarray, sites=ACCELEROMETERS) -> np.ndarray:
    """(len(sites), nv): vertical (wing-normal) displacement of each site per unit dof."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    out = np.zeros((len(sites), model.nv))
    jacp = np.zeros((3, model.nv))
    for i, site in enumerate(sites):
        mujoco.mj_jacSite(model, data, jacp, None, model.site(site).id)
        out[i] = data.site_xmat[model.site(site).id].reshape(3, 3)[:, 2] @ jacp
    return out


def describe(model: mujoco.MjModel, qpos: np.ndarray, K: np.ndarray, shape: np.ndarray, frequency_hz: float,
             tips_jacobian: np.ndarray | None = None) -> ModeShape:
    """The mode's shape measures; ``tips_jacobian``: ``site_vertical_jacobian(model, qpos)`` when the caller has it."""
    groups = _joint_groups(model)
    k_diag = model.jnt_stiffness[[model.dof_jntid[d] for d in range(model.nv)]]
    energy = {g: float(np.sum(k_diag[idx] * shape[idx] ** 2)) for g, idx in groups.items()}
    wing_b = energy["wing_left_bending"] + energy["wing_right_bending"]
    wing_t = energy["wing_left_torsion"] + energy["wing_right_torsion"]
    total = float(shape @ K @ shape)
    tips = (site_vertical_jacobian(model, qpos) if tips_jacobian is None else tips_jacobian) @ shape
    left = tips[[ACCELEROMETERS.index(a) for a, (s, _) in ACCEL_SITES.items() if s == "left"]]
    right = tips[[ACCELEROMETERS.index(a) for a, (s, _) in ACCEL_SITES.items() if s == "right"]]
    denom = np.linalg.norm(left) * np.linalg.norm(right)
    symmetry = float(left @ right / denom) if denom > 0 else 0.0
    # Sign changes of the bending curvature along the wing that bends most.
    side = "left" if energy["wing_left_bending"] >= energy["wing_right_bending"] else "right"
    theta = shape[groups[f"wing_{side}_bending"]]
    big = theta[np.abs(theta) > 0.1 * np.max(np.abs(theta))] if np.any(theta) else theta
    changes = int(np.sum(np.diff(np.sign(big)) != 0))
    return ModeShape(
        frequency_hz=frequency_hz, shape=shape, tip_displacement=tips,
        wing_energy_fraction=(wing_b + wing_t) / total if total > 0 else 0.0,
        torsion_fraction=wing_t / (wing_b + wing_t) if wing_b + wing_t > 0 else 0.0,
        symmetry=symmetry, bending_sign_changes=changes,
    )


def suspension_name(model: mujoco.MjModel, M: np.ndarray, shape: np.ndarray) -> str:
    """``suspension_<dof>`` of a pendulum mode: the suspension joint (``SUSPENSION_JOINTS``) whose
    diagonal mass carries most of the mode's kinetic energy; ``shape`` (nv,), ``M`` (nv, nv)."""
    energy = {n: M[d, d] * shape[d] ** 2 for n in SUSPENSION_JOINTS for d in [model.joint(n).dofadr[0]]}
    return f"suspension_{max(energy, key=energy.get).removeprefix('susp_')}"


class ClassificationError(RuntimeError):
    pass


def mac(a, b) -> float:
    """Modal assurance criterion |a^H b|^2 / ((a^H a)(b^H b)) of two (complex) shapes, in [0, 1]."""
    a, b = np.ravel(np.asarray(a, dtype=complex)), np.ravel(np.asarray(b, dtype=complex))
    if a.shape != b.shape:
        raise ValueError(f"MAC of shapes with {a.size} and {b.size} entries")
    den = np.vdot(a, a).real * np.vdot(b, b).real
    return float(abs(np.vdot(a, b)) ** 2 / den) if den > 0 else 0.0


def mac_matrix(A, B) -> np.ndarray:
    """MAC between every row of A (m, n) and every row of B (k, n): (m, k)."""
    A, B = np.atleast_2d(np.asarray(A, dtype=complex)), np.atleast_2d(np.asarray(B, dtype=complex))
    num = np.abs(A.conj() @ B.T) ** 2
    den = np.outer(np.sum(np.abs(A) ** 2, 1), np.sum(np.abs(B) ** 2, 1))
    return np.divide(num, den, out=np.zeros_like(num), where=den > 0)


def classify(described: list[ModeShape]) -> dict[str, int]:
    """Pick the six table modes (name -> position in ``described``) by shape."""
    wanted = {
        "bending_1_sym": ("bending", True, 0), "bending_1_asym": ("bending", False, 0),
        "torsion_1_sym": ("torsion", True, None), "torsion_1_asym": ("torsion", False, None),
        "bending_2_sym": ("bending", True, 1), "bending_2_asym": ("bending", False, 1),
    }
    found: dict[str, int] = {}
    for i, m in enumerate(described):
        if m.wing_energy_fraction < 0.5:  # a wing mode: most of its strain energy in the wings
            continue
        for name, (kind, sym, nodes) in wanted.items():
            if name in found or m.kind != kind or (m.symmetry > 0) != sym:
                continue
            if nodes is not None and min(m.bending_sign_changes, 1) != nodes:
                continue
            found[name] = i
            break
    # A heavily one-sided article localises a pair's modes on one wing each, and the symmetry test
    # may then read both as symmetric (or both antisymmetric): the pair is still two modes. The
    # second of a pair, whatever its symmetry, takes the name its partner left.
    for name in [n for n in MODE_NAMES if n not in found]:
        kind, _, nodes = wanted[name]
        taken = set(found.values())
        for i, m in enumerate(described):
            if i in taken or m.wing_energy_fraction < 0.5 or m.kind != kind:
                continue
            if nodes is not None and min(m.bending_sign_changes, 1) != nodes:
                continue
            found[name] = i
            break
    missing = [n for n in MODE_NAMES if n not in found]
    if missing:
        raise ClassificationError(f"no mode of the shape {missing} among the elastic modes below the cut-off")
    return {n: found[n] for n in MODE_NAMES}


def normal_modes(model: mujoco.MjModel, qpos: np.ndarray, max_hz: float = 60.0) -> Modes:
    """Undamped normal modes about ``qpos`` (a static equilibrium), classified."""
    from rig.model.linear import mass_matrix, stiffness_damping

    M = mass_matrix(model, qpos)
    K, C = stiffness_damping(model, qpos)
    w2, phi = scipy.linalg.eigh(K, M)
    freqs = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
    elastic = [i for i in range(len(freqs)) if RIGID_BODY_LIMIT_HZ < freqs[i] < max_hz]
    described = [describe(model, qpos, K, phi[:, i], freqs[i]) for i in elastic]
    table = {n: elastic[i] for n, i in classify(described).items()}
    return Modes(freqs, phi, M, K, C, described, table)
