"""FS-Hinf and FS-Hinf-set: the H-infinity suppression laws designed robustly on the sandbag uncertainty.

FS-Hinf's design set (``DesignSet``) is the first part below, FS-Hinf-set's both, on
configuration 0's flutter modes:
- the thesis's modal delta (``rig.aero.robust_flutter.perturbed``: each uncertain mode's frequency
  w_k (1 + U_k delta), K -> S K S, the damping ratios kept) with one repeated real delta over the
  range the U fit spans: ``rig.analysis.lft.uncertainty_coefficients`` defines delta = tau /
  tau_max, so the bare article is delta = 0 and the heaviest loading fitted delta = 1 (bags only
  add mass: delta < 0 is no loading of the rig). ``FAMILY`` samples that range;
- the bag set's loaded vertices (``vertices``): the heaviest bag at each end of the span and chord
  ranges, both wings alike (the ``bag-set`` rule's repeated structure, ``rig.aero.bag_set``), each
  member's own M, C, K on the nominal modes. The bag set is the uncertainty the robust flutter
  margin and the Monte Carlo assess (``[uncertainty] flutter_margin_U``); the family's members are
  mass-free frequency shifts, none of which moves the mass aft as the set's corners do, so
  FS-Hinf-set is the law designed on the set its margin assesses. Its vertices are where the
  set's open loop is worst (the margin's search ends on one in both structures, README); the 64
  vertices of the independent structure would cost a model build each on every design. FS-Hinf
  stays the suite's robust law and FS-Hinf-set an opt-in one (README, "FS-Hinf on the bag set":
  what each does on the rig and in the margin).

Why not the small-gain (complex mu) guarantee the nominal design's delta channel aims at: the
perturbation is a real stiffness change, and on a lightly damped mode that the ailerons barely
move a complex delta of size zeta_k / |U_k| already puts a pole on the unit circle, where no real
frequency shift can (a stable isolated mode stays stable at any frequency): with the second
bending modes left alone by the 3 Hz roll-off (there against spillover) the closed loop's spectral
radius on the delta channels stays above 1 (the README's figures), a floor no D-scaling lowers,
while the real set is stabilisable. The robust law is found by the worst-case iteration of
robust design (alternating synthesis and worst-case analysis over a finite set of plants): the
synthesis (``suppression.hinf``: its weights and delta channel) on the member whose open loop
grows fastest at the design speed, then, while the closed loop grows at some member, again on
the member whose closed loop grows fastest or, when that one was synthesised on already (two
members trading places), on the next member in the open loop's order, at most ``MAX_DESIGNS``
syntheses, never twice on one member; the law is offered only if the closed loop decays at every member of the set
(``set_growth``), otherwise ``DesignLimitError``, as for a speed with no admissible controller.
On the family alone (FS-Hinf) the first synthesis is on the family's fastest-growing member, so
wherever that law decays over the family it is the law of the single-synthesis rule before the
iteration.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from rig.aero import emulation, robust_flutter, suppression

FAMILY = np.linspace(0.0, 1.0, 11)  # delta: the bare article to the heaviest loading the U fit spans
MAX_DESIGNS = 4  # syntheses per speed in the worst-case iteration


def with_basis(em: emulation.EmulationModel, basis) -> emulation.EmulationModel:
    """``em`` with its structure replaced by ``basis`` (``ModalBasis`` on the same mode shapes)."""
    return dataclasses.replace(em, tm=dataclasses.replace(em.tm, basis=basis))


def member(em: emulation.EmulationModel, U: dict[str, float], delta: float) -> emulation.EmulationModel:
    """The configuration's model with its basis the family member at ``delta`` (the margin's family)."""
    return with_basis(em, robust_flutter.perturbed(em.tm.basis, U, delta))


def open_loop_growth(em: emulation.EmulationModel, speed: float, density: float) -> float:
    """The largest growth rate (1/s) of the rig's sampled open loop at ``speed`` (m/s)."""
    return suppression.growth(suppression._continuous(np.linalg.eigvals(suppression.sampled_plant(em, speed, density).A)))[0]


def vertices(params, configs, nominal: emulation.EmulationModel) -> tuple[tuple[str, object], ...]:
    """((description, ``ModalBasis``), ...) the bag set's loaded repeated vertices on ``nominal``'s
    flutter modes: ``params`` the article's parameters, ``configs`` the configurations whose bags
    span the set (``rig.model.configurations.sandbag_ranges``)."""
    import rig
    from rig.aero import bag_flutter, bag_set
    from rig.model import configurations as cf

    the_set = bag_set.BagSet(cf.sandbag_ranges(configs), params, "repeated")
    corners = [the_set.configuration(u) for u in np.array(np.meshgrid(*[[0.0, 1.0]] * 3, indexing="ij")).reshape(3, -1).T]
    a0 = rig.build_article(params, cf.Configuration(0, "nominal"))
    modes0 = rig.normal_modes(a0.model, a0.qpos_eq)
    out, seen = [], set()
    for c in corners:
        if c.sandbags and bag_set.key(c) not in seen:
            seen.add(bag_set.key(c))
            a = rig.build_article(params, c)
            out.append((bag_set.describe(c), bag_flutter.on_nominal_modes(nominal.tm.basis, rig.normal_modes(a.model, a.qpos_eq), modes0)))
    return tuple(out)


@dataclass(frozen=True)
class DesignSet:
    """A robust law's design set on the nominal model: ``U`` {mode: U} and ``deltas`` the frequency
    family, ``vertices`` ((description, ``ModalBasis``), ...) the bag set's (``vertices``; empty for FS-Hinf)."""

    U: dict
    vertices: tuple
    deltas: np.ndarray = dataclasses.field(default_factory=lambda: FAMILY.copy())

    def members(self, em: emulation.EmulationModel) -> dict[str, emulation.EmulationModel]:
        """{name: the member's model}: 'delta 0.3', ..., then each vertex's description."""
        out = {f"delta {d:g}": member(em, self.U, d) for d in self.deltas}
        out.update((name, with_basis(em, b)) for name, b in self.vertices)
        return out


def design_set(params, configs, nominal: emulation.EmulationModel, U: dict[str, float] | None = None,
               name: str = "FS-Hinf-set") -> DesignSet:
    """The ``DesignSet`` of the robust law ``name`` (``suppression.ROBUST_NAMES``): ``FS-Hinf`` the
    frequency family alone, ``FS-Hinf-set`` the family and the bag set's vertices of ``params``'
    article with ``configs``' bags (``U`` default ``design_U()``)."""
    if name not in suppression.ROBUST_NAMES:
        raise ValueError(f"design set of {name!r}: expected one of {suppression.ROBUST_NAMES}")
    U = suppression.design_U() if U is None else U
    return DesignSet(U, vertices(params, configs, nominal) if name == "FS-Hinf-set" else ())


def _fastest(growths: dict[str, float]) -> str:
    return max(growths, key=growths.get)  # the first of equals


def worst_member(em: emulation.EmulationModel, speed: float, density: float, U: dict[str, float], deltas=FAMILY) -> float:
    """The delta of ``deltas`` whose open loop grows fastest at ``speed`` (the first of equals)."""
    g = [open_loop_growth(member(em, U, d), speed, density) for d in deltas]
    return float(np.asarray(deltas)[int(np.argmax(g))])


def family_growth(em: emulation.EmulationModel, speed: float, density: float, controller, U: dict[str, float],
                  deltas=FAMILY) -> np.ndarray:
    """(len(deltas),) the closed loop's largest growth rate (1/s) in the rig's sampled loop at each member."""
    return np.array([suppression.growth(suppression.closed_loop_poles(member(em, U, d), speed, density, controller))[0]
                     for d in deltas])


def set_growth(members: dict, speed: float, density: float, controller) -> dict[str, float]:
    """{member: the closed loop's largest growth rate (1/s)} in the rig's sampled loop at ``speed``."""
    return {n: suppression.growth(suppression.closed_loop_poles(m, speed, density, controller))[0] for n, m in members.items()}


@dataclass(frozen=True)
class RobustDesign:
    """One robust design: ``gamma`` (the central controller's), ``member`` the design member's
    name, ``tried`` the members synthesised on in turn, ``growth`` {member: closed loop 1/s}."""

    gamma: float
    member: str
    tried: tuple
    growth: dict


def hinf_worst_case(em: emulation.EmulationModel, speed: float, density: float, design: DesignSet, *, name: str = "FS-Hinf"):
    """The robust law ``name`` at ``speed`` (m/s) on ``em`` (the nominal configuration's model) robust on
    ``design`` (the module text): (a ``DiscreteController`` as ``suppression.hinf``'s,
    ``RobustDesign``). Raises ``DesignLimitError`` when no synthesis of the iteration is admissible
    or none decays at every member."""
    members = design.members(em)
    open_loop = {n: open_loop_growth(m, speed, density) for n, m in members.items()}
    order = sorted(open_loop, key=lambda n: -open_loop[n])  # stable: the first of equals first
    at, tried, last = order[0], [], None
    while at is not None and len(tried) < MAX_DESIGNS:
        tried.append(at)
        try:
            law, gamma = suppression.hinf(members[at], float(speed), density, design.U, name=name)
        except suppression.DesignLimitError as exc:
            last = str(exc)
            break
        g = set_growth(members, speed, density, law)
        worst = _fastest(g)
        if g[worst] < 0:
            return law, RobustDesign(float(gamma), at, tuple(tried), g)
        last = f"grows at {g[worst]:+.3g} 1/s at the member {worst}"
        at = worst if worst not in tried else next((n for n in order if n not in tried), None)
    raise suppression.DesignLimitError(f"{name} at {speed:g} m/s: no design of the worst-case iteration (on "
                                       f"{'; then '.join(tried)}) decays at every member of the sandbag set: {last}")


def schedule(name: str, em: emulation.EmulationModel, nominal: emulation.EmulationModel, density: float, params, configs,
             parameters=None, configurations=None):
    """speed -> the suite's law ``name`` as the tunnel and the flutter campaign schedule it
    (``suppression.scheduled``): the H-infinity laws' U from the ``parameters`` and
    ``configurations`` files (``suppression.design_U``), the robust laws' design set from the
    article's ``params`` and the ``configs`` (``design_set``)."""
    U = suppression.design_U(parameters, configurations) if name in suppression.HINF_NAMES else None
    robust = design_set(params, configs, nominal, U, name) if name in suppression.ROBUST_NAMES else None
    return suppression.scheduled(name, em, nominal, density, U=U, design=robust)
