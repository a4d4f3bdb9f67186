"""The sandbags' matrices on the nominal flutter modes: the robust flutter margin's ``bags`` family.

A sandbag is mass at a place on a wing. It changes the article's mass matrix (the bag's rigid
mass and inertia: rig.analysis.bag_family's dM), its stiffness (the weight's geometric stiffness
and, through the equilibrium the weight moves, the suspension's and the springs' load stiffening)
and its damping (the builder re-tunes the modal dampers to Table A's ratios on every
configuration, ``rig.model.build.modal_damper_terms``). It does not change the wetted surface, so
on a fixed set of mode shapes the generalised aerodynamic forces (the Roger fit) are the bags'-free
article's. On the nominal article's flutter modes Phi0 (mass-normalised, ``FlutterSetup.aeroelastic``)
configuration c is then, to the Ritz truncation,

    (I + dM_c) eta'' + (C0 + dC_c) eta' + (K0 + dK_c) eta = q Q0(s) eta,
    dX_c = Phi0^T (X_c - X_0) Phi0,  X_c the configuration's own linear model about its equilibrium,

which keeps what a frequency-only delta drops: the generalised mass each mode gains (so the
aerodynamic forces per unit generalised mass fall), the inertial couplings between modes (a bag
off the elastic axis couples bending and torsion; a bag on one wing couples the symmetric and
antisymmetric modes) and the suspension's load stiffening.

The family (the thesis's rule, Callahan 2019 section 6, applied to the matrices in place of the
frequencies): each entry of dX_c is fitted by ordinary least squares against the added-mass moment
tau_c over the seven configurations, and its slope times tau_max is the family's matrix per unit
delta = tau / tau_max; configuration 0's own matrices are the nominal (as the frequency family
takes configuration 0's frequencies). The uncertain channels are the two wings' bags: each wing's
dX_c is the article carrying only that wing's bags of configuration c, each wing fitted against the
configuration's delta; the repeated delta moves both wings together. delta lies in [0, 1]: a bag
only adds mass, and delta = tau / tau_max spans the configurations from the bare article (0) to the
largest moment (1).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from rig.aero.structure import ModalBasis

WINGS = ("left", "right")
SOURCE = "bag matrices, thesis OLS on tau (twin survey)"


class BagFlutterError(ValueError):
    """A bag family that cannot be built or a member outside it."""


def projected(basis: ModalBasis, modes, nominal) -> np.ndarray:
    """(3, m, m) Phi0^T (X - X0) Phi0 for X = M, C, K of ``modes`` (``rig.model.modal.Modes``) against ``nominal``'s."""
    P = basis.shapes
    return np.array([P.T @ (getattr(modes, x) - getattr(nominal, x)) @ P for x in ("M", "C", "K")])


def on_nominal_modes(basis: ModalBasis, modes, nominal) -> ModalBasis:
    """``modes``' own linear model (a configuration's) on the nominal ``basis``: the family's exact
    member for that configuration (the check of the representation, not the margin)."""
    one = MatrixFamily(basis, projected(basis, modes, nominal)[None], ("configuration",), np.zeros((1, 3, basis.m, basis.m)))
    return one.member(1.0)


def wing_matrices(surveyed: dict, basis: ModalBasis, params) -> dict[int, np.ndarray]:
    """{config: (2, 3, m, m)}: per wing (``WINGS``) the projected matrices of the article carrying only
    that wing's bags of the configuration (zero for a wing without bags, and for configuration 0)."""
    import rig

    if 0 not in surveyed:
        raise BagFlutterError(f"the bag family needs the nominal configuration 0 (have {sorted(surveyed)})")
    nominal = surveyed[0].modes
    out = {}
    for c, s in surveyed.items():
        per = np.zeros((len(WINGS), 3, basis.m, basis.m))
        for k, wing in enumerate(WINGS):
            bags = tuple(b for b in s.article.config.sandbags if b.wing == wing)
            if bags and c != 0:
                one = rig.build_article(params, dataclasses.replace(s.article.config, sandbags=bags))
                per[k] = projected(basis, rig.normal_modes(one.model, one.qpos_eq), nominal)
        out[c] = per
    return out


def thesis_slopes(moments: dict[int, float], matrices: dict[int, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(slope x tau_max, r^2), each shaped as one configuration's matrices: the OLS of every entry
    against tau (with an intercept, as ``rig.analysis.lft.uncertainty_coefficients``); r^2 nan where
    an entry does not vary."""
    cs = sorted(moments)
    tau = np.array([moments[c] for c in cs], dtype=float)
    if tau.size < 3 or np.ptp(tau) <= 0:
        raise BagFlutterError(f"the bag family's fit needs at least 3 configurations with distinct added-mass moments (have {tau.size})")
    Y = np.array([matrices[c] for c in cs]).reshape(len(cs), -1)
    X = np.column_stack([np.ones_like(tau), tau])
    coef, *_ = np.linalg.lstsq(X, Y, rcond=None)
    ss = np.sum((Y - Y.mean(axis=0)) ** 2, axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        r2 = np.where(ss > 0, 1 - np.sum((Y - X @ coef) ** 2, axis=0) / ss, np.nan)
    shape = matrices[cs[0]].shape
    return (coef[1] * tau.max()).reshape(shape), r2.reshape(shape)


@dataclass(frozen=True)
class MatrixFamily:
    """The nominal ``basis`` plus delta_j x ``dX[j]`` ((p, 3, m, m): per channel the M, C, K per unit
    delta), ``channels`` its p names, ``r2`` the fit's (p, 3, m, m); delta in ``bounds``
    (``rig.aero.robust_flutter`` family protocol)."""

    basis: ModalBasis
    dX: np.ndarray
    channels: tuple[str, ...]
    r2: np.ndarray
    bounds: tuple[float, float] = (0.0, 1.0)

    @property
    def modes(self) -> tuple[str, ...]:
        return self.channels

    @property
    def coefficients(self) -> tuple[float, ...]:
        """Per channel the largest relative change of a mode's generalised mass at delta = 1 (1)."""
        return tuple(float(np.max(np.abs(np.diag(d[0])))) for d in self.dX)

    def matrices(self, delta) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        d = np.broadcast_to(np.asarray(delta, dtype=float), (len(self.channels),))
        if not np.all(np.isfinite(d)):
            raise BagFlutterError(f"delta {d.tolist()}: need finite values")
        add = np.tensordot(d, self.dX, axes=1)
        b = self.basis
        return b.M + add[0], b.C + add[1], b.K + add[2]

    def member(self, delta) -> ModalBasis:
        M, C, K = self.matrices(delta)
        if not self._positive(M):
            raise BagFlutterError(f"delta {np.asarray(delta).tolist()}: the family's mass matrix is not positive definite")
        f = np.sqrt(np.clip(np.diag(K) / np.diag(M), 0, None)) / (2 * np.pi)
        return ModalBasis(self.basis.shapes, f, self.basis.names, 0.5 * (M + M.T), C, 0.5 * (K + K.T))

    def feasible(self, delta) -> bool:
        return self._positive(self.matrices(delta)[0])

    def cap(self, cap: float) -> float:
        """``cap``, lowered until the mass matrix stays positive definite on the repeated delta."""
        while cap > 1e-3 and not self.feasible(cap):
            cap *= 0.9
        return cap

    @staticmethod
    def _positive(M) -> bool:
        try:
            np.linalg.cholesky(0.5 * (M + M.T))
            return True
        except np.linalg.LinAlgError:
            return False

    def frequency_shift(self) -> np.ndarray:
        """(m,) each mode's frequency factor minus 1 at delta = 1 from the diagonal terms (a
        frequency-only reading of the family, for the flutter_uncertainty.csv table)."""
        M, _, K = self.matrices(1.0)
        return np.sqrt(np.diag(K) / np.diag(M) / np.diag(self.basis.K)) - 1


def bag_family(surveyed: dict, basis: ModalBasis, params) -> MatrixFamily:
    """The thesis-rule family of the two wings' bags on ``basis`` (configuration 0's flutter modes),
    from ``surveyed`` (``rig.analysis.mode_uncertainty.survey``, the seven configurations)."""
    moments = {c: s.moment_kg_m for c, s in surveyed.items()}
    slope, r2 = thesis_slopes(moments, wing_matrices(surveyed, basis, params))
    return MatrixFamily(basis, slope, tuple(f"{w}_bags" for w in WINGS), r2)


def table_rows(family: MatrixFamily) -> list[tuple]:
    """``rig.analysis.mode_uncertainty.TABLE_HEADER`` rows: per mode the family's frequency factor
    minus 1 at delta = 1 (diagonal reading) and the r^2 of its generalised mass's fit (both wings')."""
    b, shift = family.basis, family.frequency_shift()
    dm = np.diagonal(family.dX[:, 0], axis1=1, axis2=2)  # (p, m)
    r2 = np.diagonal(family.r2[:, 0], axis1=1, axis2=2)
    weight = np.abs(dm) / np.where(np.abs(dm).sum(axis=0) > 0, np.abs(dm).sum(axis=0), 1)
    fit = np.nansum(weight * r2, axis=0)  # the wings' r^2, weighted by their share of the mode's added mass
    return [(n, float(b.frequencies_hz[k]), float(shift[k]), SOURCE, float(shift[k]), float(fit[k])) for k, n in enumerate(b.names)]
