"""The sandbag family: the nominal article carrying configuration c's sandbags at delta times their mass.

The thesis's uncertainty is the sandbags, and a sandbag is mass and inertia at a place on a wing.
The modal-delta family (``rig.analysis.sampled_robustness``) moves the modes' frequencies only;
the bags also change the shapes (and so the loop's couplings). This family adds the bags to the
rig's full linear model and re-solves its modes at each delta, so shapes and frequencies both move:

    M(delta) = M0 + delta dM_c,   K(delta) = K0 + delta dK_c            (about the nominal equilibrium q0)

- dM_c: the bags' rigid-body mass matrix at q0, each bag the box ``rig.model.article`` gives it
  (its mass, footprint and height on its wing segment): sum m Jp^T Jp + Jr^T R I R^T Jr.
- dK_c: the geometric stiffness of the bags' weight at q0, -d(Jp^T m g)/dq.
- Damping: the nominal article's own (joints, springs, stingers, feet) plus the modal dampers
  re-tuned to Table A's ratios on the member's table modes by the builder's rule
  (``rig.model.build.modal_damper_terms``), as every configuration of the rig is built.
- Held at q0 (the approximation): the bags' weight moves the equilibrium (by millimetres or
  milliradians), which the family does not follow, nor the stingers' re-alignment; the input
  and output matrices are the nominal's. The bags keep configuration c's footprint at every delta
  (their density scales).

At delta = 1 the member stands for configuration c's own linear model (the test holds it to that);
at delta = 0 it is the nominal article's. Each member's modes come from eigh(K, M), classified as
``rig.model.modal`` classifies the built article's, in a ``ModalModel`` as ``modal_model.rig_model``
builds it. The sweep runs delta from 0 to delta_max_c = ``[uncertainty] bag_family_max_moment`` x
tau_max / tau_c (tau the added-mass moment) in the rig's sampled loop, with the modal-delta sweep's
search: the first delta where the loop's spectral radius reaches 1 (``instability``, the frequency
and mode) or ``sweep limit``.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import mujoco
import numpy as np
import scipy.linalg

from rig.analysis import modal_model as mm
from rig.analysis.mode_uncertainty import uncertainty_entry
from rig.analysis.robustness import COMPUTE_DELAY_S, held_plant, largest_pole, rig_loop
from rig.analysis.sampled_robustness import INSTABILITY, SWEEP_LIMIT, Failure, first_failure, mode_near
from rig.model import linear, modal
from rig.model.build import modal_damper_terms
from rig.model.reference import damping_ratios

BAG_PREFIX = "sandbag_"


class BagFamilyError(ValueError):
    """A sandbag family that cannot be built (no bags, articles that do not share their joints)."""


def max_moment(parameters=None) -> float:
    """``[uncertainty] bag_family_max_moment`` (fraction of tau_max), validated."""
    return uncertainty_entry("bag_family_max_moment", "1", lambda v: v > 0 and math.isfinite(v), "a positive number", parameters)


def _bags(article) -> list[tuple[int, float]]:
    """(geom id, mass kg) of the article's sandbags (geoms ``sandbag_<k>``, k the configuration's order)."""
    out = []
    for k, bag in enumerate(article.config.sandbags, start=1):
        out.append((article.model.geom(f"{BAG_PREFIX}{k}").id, bag.mass))
    return out


def _bag_jacobians(article, qpos: np.ndarray):
    """Per sandbag at ``qpos``: (mass kg, Jp (3, nv) of its centre, Jr (3, nv), its rotation R, its box's half sizes m)."""
    model = article.model
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    for g, m in _bags(article):
        jp, jr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
        mujoco.mj_jac(model, data, jp, jr, data.geom_xpos[g], model.geom_bodyid[g])
        yield m, jp, jr, data.geom_xmat[g].reshape(3, 3), model.geom_size[g]


def bag_mass_matrix(article, qpos: np.ndarray) -> np.ndarray:
    """(nv, nv) the sandbags' mass matrix at ``qpos``: each a uniform box (half sizes a, b, c)."""
    M = np.zeros((article.model.nv, article.model.nv))
    for m, jp, jr, R, half in _bag_jacobians(article, qpos):
        a2 = half ** 2
        inertia = m / 3 * np.array([a2[1] + a2[2], a2[0] + a2[2], a2[0] + a2[1]])
        M += m * jp.T @ jp + jr.T @ (R * inertia) @ R.T @ jr
    return M


def _bag_weight(article, qpos: np.ndarray) -> np.ndarray:
    """(nv,) generalised force of the sandbags' weight at ``qpos``."""
    g = article.model.opt.gravity
    return sum((jp.T @ (m * g) for m, jp, *_ in _bag_jacobians(article, qpos)), np.zeros(article.model.nv))


def bag_weight_stiffness(article, qpos: np.ndarray, eps: float = 1e-6) -> np.ndarray:
    """(nv, nv) geometric stiffness -df/dq of the sandbags' weight at ``qpos`` (central differences), symmetrised."""
    nv = article.model.nv
    K = np.zeros((nv, nv))
    for i in range(nv):
        dq = np.zeros(nv)
        dq[i] = eps
        K[:, i] = -(_bag_weight(article, qpos + dq) - _bag_weight(article, qpos - dq)) / (2 * eps)
    return 0.5 * (K + K.T)


def structural_damping(article) -> np.ndarray:
    """(nv, nv) the article's damping at its equilibrium without the modal dampers (joints, springs, stingers, feet)."""
    model = copy.copy(article.model)
    for t in range(model.ntendon):
        if model.tendon(t).name.startswith("modal_damper_"):
            model.tendon_damping[t] = 0.0
    return linear.stiffness_damping(model, article.qpos_eq)[1]


@dataclass(frozen=True)
class BagFamily:
    """Configuration ``config``'s bags on the nominal article (matrices (nv, nv), about q0)."""

    config: int
    nominal: object  # the nominal ArticleModel (its model classifies the members' modes)
    M0: np.ndarray
    K0: np.ndarray
    C_struct: np.ndarray
    dM: np.ndarray
    dK: np.ndarray
    Bq: np.ndarray  # (nv, n_in) the nominal's input matrix
    Jy: np.ndarray  # (4, nv) the nominal's output matrix (in/s^2)
    tips: np.ndarray  # (4, nv) the sensor sites' vertical displacement per unit dof (m), for the classification
    delta_max: float
    moment_kg_m: float  # configuration c's added-mass moment tau_c
    _members: dict = field(default_factory=dict, compare=False, repr=False)  # delta -> member (the sweeps share their grid)
    _held: dict = field(default_factory=dict, compare=False, repr=False)  # (delta, dt, delay) -> robustness.held_plant

    def member(self, delta: float) -> mm.ModalModel:
        """The rig's full modal model of the article with delta x configuration c's bags."""
        key = float(delta)
        if key not in self._members:
            self._members[key] = self._build(key)
        return self._members[key]

    def held(self, delta: float, dt: float, delay_s: float) -> tuple:
        """``robustness.held_plant`` of the member at ``delta`` (kept: every controller's sweep shares it)."""
        key = (float(delta), dt, delay_s)
        if key not in self._held:
            self._held[key] = held_plant(self.member(delta), dt, delay_s)
        return self._held[key]

    def _build(self, delta: float) -> mm.ModalModel:
        M, K = self.M0 + delta * self.dM, self.K0 + delta * self.dK
        w2, Phi = scipy.linalg.eigh(K, M)
        f = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
        model, q = self.nominal.model, self.nominal.qpos_eq
        elastic = [i for i in range(len(f)) if modal.RIGID_BODY_LIMIT_HZ < f[i] < 60.0]
        try:
            found = modal.classify([modal.describe(model, q, K, Phi[:, i], f[i], self.tips) for i in elastic])
        except modal.ClassificationError as exc:
            raise mm.ModelError(f"configuration {self.config}'s bags at delta = {delta:g}: {exc}") from None
        table = {n: elastic[i] for n, i in found.items()}
        C = self.C_struct.copy()
        floor = self.nominal.params["simulation"]["modal_damper_floor"]
        for _, c, d in modal_damper_terms(M, self.C_struct, Phi, f, table, damping_ratios(), floor):
            C += d * np.outer(c, c)
        names = [f"mode_{i}" for i in range(len(f))]
        for n, i in table.items():
            names[i] = n
        return mm.ModalModel(tuple(names), f, Phi.T @ C @ Phi, (Phi.T @ self.Bq).T, self.Jy @ Phi, source=f"rig-bags-cfg{self.config}")


def families(surveyed: dict, parameters=None) -> dict[int, BagFamily]:
    """{c: BagFamily} for each bagged configuration of ``surveyed`` (``mode_uncertainty.survey``, with 0)."""
    if 0 not in surveyed:
        raise BagFamilyError(f"the sandbag families need the nominal configuration 0 (have {sorted(surveyed)})")
    nominal = surveyed[0]
    a0, q0 = nominal.article, nominal.article.qpos_eq
    moments = {c: s.moment_kg_m for c, s in surveyed.items() if c != 0 and s.article.config.sandbags}
    if not moments:
        raise BagFamilyError("no configuration carries a sandbag: there is no sandbag family")
    tau_max, frac = max(moments.values()), max_moment(parameters)  # over the configurations surveyed (all seven in the callers)
    C_struct = structural_damping(a0)
    Bq, Jy = mm.input_matrix(a0.model, q0), mm.output_matrix(a0.model, q0)
    tips = modal.site_vertical_jacobian(a0.model, q0)
    joints = [a0.model.joint(j).name for j in range(a0.model.njnt)]
    out = {}
    for c in moments:
        art = surveyed[c].article
        if [art.model.joint(j).name for j in range(art.model.njnt)] != joints:
            raise BagFamilyError(f"configuration {c}'s article does not share the nominal's joints: its bags cannot be moved onto it")
        out[c] = BagFamily(c, a0, nominal.modes.M, nominal.modes.K, C_struct, bag_mass_matrix(art, q0), bag_weight_stiffness(art, q0),
                           Bq, Jy, tips, frac * tau_max / moments[c], moments[c])
    return out


def stability_sweep(family: BagFamily, controller, delay_s: float = COMPUTE_DELAY_S, **loop) -> Failure:
    """First delta in [0, delta_max] where ``controller`` (a DiscreteController) loses stability in
    the rig's sampled loop on the family (``instability``, its frequency and mode), else ``sweep limit``
    (``loop``: ``robustness.rig_loop``'s other options)."""
    def unstable(delta: float):
        try:
            p = family.member(delta)
            held = family.held(delta, controller.dt, delay_s)
        except mm.ModelError:
            return SWEEP_LIMIT, math.nan, ""
        rho, f = largest_pole(np.linalg.eigvals(rig_loop(p, controller, delay_s, held=held, **loop).A), controller.dt)
        return None if rho < 1.0 else (INSTABILITY, f, mode_near(p, f))

    return first_failure(unstable, 1.0, family.delta_max)
