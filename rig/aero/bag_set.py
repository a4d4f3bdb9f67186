"""The robust flutter margin over the set of physical sandbag loadings: the ``bag-set`` rule.

The set is what the Monte Carlo draws from (``rig.model.configurations.random_configurations``):
one bag per wing, its mass (kg, from 0; a bag under ``MIN_DRAWN_KG`` is left off), span station (m)
and chord fraction each within ``sandbag_ranges`` (the seven configurations' bags), its footprint
on the wing (``validate``: a heavy bag cannot sit as near an edge as a light one). A member is
represented exactly as ``rig.aero.bag_flutter.on_nominal_modes`` represents a configuration: its
own linear model's M, C, K projected on configuration 0's flutter modes, with configuration 0's
aerodynamics (the bags do not change the wetted surface). No fit: the only approximations are
the Ritz truncation to the nominal modes and the search.

Coordinates: u in [0, 1]^p, per wing (mass, span, chord fraction) scaled onto the ranges; the span
and then the chord fraction are clipped onto the interval that keeps that mass's footprint on the
wing (so the map covers the feasible set, its infeasible corners landing on the feasible boundary),
and rounded to the sampler's 1e-4. Structures: ``"independent"`` (p = 6: each wing its own bag, the
Monte Carlo's set) and ``"repeated"`` (p = 3: the same bag at the same place on both wings, the
subset a repeated delta would move).

The search (``search``), deterministic for a given ``seed``: every vertex of the u-box, its centre
and ``n_random`` seeded uniform points; then a compass search (each coordinate +-step in a fixed
order, the first improvement taken, the step halved when none, down to ``min_step``) from each of
the ``starts`` best distinct members. The worst case found is a member of the set, so its flutter
speed is an **upper bound on the set's true worst-case speed** (the true one may lie lower). The
speed need not be smooth over the set: the twin attaches a bag rigidly to the one wing segment
under its centre (``rig.model.article``), so it jumps where the centre crosses a segment's joint,
and a worst case can sit at such an edge; the final step (1/128 of a range: about 2 mm of span)
says how near the search comes to it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from rig.aero import bag_flutter, robust_flutter as rf
from rig.aero.structure import ModalBasis

STRUCTURES = {"independent": 6, "repeated": 3}
QUANTITIES = ("mass", "span", "chord_fraction")
UNITS = {"mass": "kg", "span": "m", "chord_fraction": "1"}
NAMES = tuple(f"{w}_{q}" for w in ("left", "right") for q in ("mass_kg", "span_m", "chord_fraction"))
SOURCE = "one bag per wing within rig.model.configurations.sandbag_ranges (the Monte Carlo's set), exact on the nominal modes"
SET_HEADER = ("quantity", "unit", "min", "max", "source")


class BagSetError(ValueError):
    """A bad input to the bag-set margin, named before any work."""


def _inward(lo: float, hi: float) -> tuple[float, float]:
    return math.ceil(lo * 1e4 - 1e-9) / 1e4, math.floor(hi * 1e4 + 1e-9) / 1e4


@dataclass(frozen=True)
class BagSet:
    """The set over ``ranges`` (``sandbag_ranges``: {quantity: (min, max)}) on the article of
    ``params``; ``structure`` one of ``STRUCTURES``."""

    ranges: dict
    params: object
    structure: str = "independent"

    def __post_init__(self):
        if self.structure not in STRUCTURES:
            raise BagSetError(f"structure {self.structure!r}: expected one of {tuple(STRUCTURES)}")
        for q in QUANTITIES:
            lo, hi = self.ranges.get(q, (math.nan, math.nan))
            if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi) or (q == "mass" and lo < 0):
                raise BagSetError(f"sandbag range {q} = {self.ranges.get(q)!r}: need finite min <= max (mass >= 0)")

    @property
    def dim(self) -> int:
        return STRUCTURES[self.structure]

    def bag(self, wing: str, u) -> object | None:
        """The wing's ``Sandbag`` at u = (mass, span, chord) in [0, 1]^3, clipped onto the wing; None if too light."""
        from rig.model import configurations as cf

        u = np.clip(np.asarray(u, dtype=float), 0, 1)
        (m0, m1), (s0, s1), (c0, c1) = (self.ranges[q] for q in QUANTITIES)
        mass = round(m0 + u[0] * (m1 - m0), 4)
        if mass < cf.MIN_DRAWN_KG:
            return None
        half = cf.Sandbag(wing, 0.0, 0.0, mass).footprint / 2
        lo, hi = _inward(max(s0, half), min(s1, self.params["wing"]["semi_span"] - half))
        span = min(max(round(s0 + u[1] * (s1 - s0), 4), lo), hi)
        c = cf.chord_at(self.params, span)
        clo, chi = _inward(max(c0, half / c), min(c1, 1 - half / c))
        if lo > hi or clo > chi:
            raise BagSetError(f"a {mass} kg bag's footprint ({2 * half:.3f} m) does not fit on the {wing} wing within the ranges {self.ranges}")
        return cf.Sandbag(wing, span, min(max(round(c0 + u[2] * (c1 - c0), 4), clo), chi), mass)

    def configuration(self, u):
        """The member at ``u`` (``dim`` values in [0, 1]) as a validated ``Configuration``."""
        from rig.model import configurations as cf

        u = np.asarray(u, dtype=float)
        if u.shape != (self.dim,) or not np.all(np.isfinite(u)):
            raise BagSetError(f"u {u.tolist()}: need {self.dim} finite coordinates in [0, 1]")
        per = (u[:3], u[3:]) if self.dim == 6 else (u, u)
        bags = tuple(b for w, x in zip(cf.WINGS, per) if (b := self.bag(w, x)) is not None)
        config = cf.Configuration(-1, "bag-set member", bags, cf.describe_sandbags(bags))
        cf.validate(config, self.params, "bag-set member")
        return config

    def rows(self) -> list[tuple]:
        """``SET_HEADER`` rows: the ranges (flutter_uncertainty.csv of the ``bag-set`` rule)."""
        return [(q, UNITS[q], *self.ranges[q], SOURCE) for q in QUANTITIES]


def key(config) -> tuple:
    """A member's identity (its bags, to the sampler's rounding)."""
    return tuple(sorted((b.wing, b.mass, b.span, b.chord_fraction) for b in config.sandbags))


def describe(config) -> str:
    """'left 2.4858 kg at 0.4568 m, chord 0.7696; right none' (the robust_flutter.csv cell)."""
    bags = {b.wing: b for b in config.sandbags}
    return "; ".join(f"{w} {bags[w].mass:g} kg at {bags[w].span:g} m, chord {bags[w].chord_fraction:g}" if w in bags else f"{w} none"
                     for w in ("left", "right"))


def physical(config) -> tuple[float, ...]:
    """(left mass kg, span m, chord, right mass, span, chord); a bare wing's mass 0 and position nan."""
    bags = {b.wing: b for b in config.sandbags}
    return tuple(x for w in ("left", "right") for x in ((bags[w].mass, bags[w].span, bags[w].chord_fraction) if w in bags
                                                          else (0.0, math.nan, math.nan)))


@dataclass
class Members:
    """Each member's matrices on the nominal modes and its flutter (speed m/s, Hz) per band, cached
    by ``key``: ``basis``/``nominal_modes``/``rfa`` configuration 0's flutter modes, normal modes
    (``rig.model.modal.Modes``) and Roger fit; ``density`` kg/m^3, ``speeds`` m/s; optional
    ``controller`` and ``ch`` (``rig.aero.robust_flutter``'s closed loop)."""

    basis: ModalBasis
    nominal_modes: object
    rfa: object
    density: float
    speeds: np.ndarray
    params: object
    controller: object = None
    ch: object = None
    tol: float = 1e-3
    built: int = field(default=0, init=False)
    _bases: dict = field(default_factory=dict, init=False)
    _speeds: dict = field(default_factory=dict, init=False)

    def member(self, config) -> ModalBasis:
        k = key(config)
        if k not in self._bases:
            import rig

            if not config.sandbags:
                self._bases[k] = self.basis
            else:
                a = rig.build_article(self.params, config)
                self._bases[k] = bag_flutter.on_nominal_modes(self.basis, rig.normal_modes(a.model, a.qpos_eq), self.nominal_modes)
                self.built += 1
        return self._bases[k]

    def flutter(self, config, band_hz) -> tuple[float, float]:
        k = (key(config), band_hz)
        if k not in self._speeds:
            b = self.member(config)
            pb = rf.Problem(b, self.rfa, self.density, self.speeds, {b.names[0]: 0.0}, self.controller, self.ch, band_hz, self.tol)
            self._speeds[k] = pb.flutter_speed(0.0)
        return self._speeds[k]


def compass(f: Callable[[np.ndarray], float], x: np.ndarray, v: float, step: float, min_step: float, tol: float,
            max_calls: int) -> tuple[np.ndarray, float, int]:
    """Minimise ``f`` over [0, 1]^p from ``x`` (f(x) = ``v``): +-``step`` on each coordinate in
    order, the first improvement by more than ``tol`` taken, the step halved when none improves,
    until it is below ``min_step`` or ``max_calls`` calls; returns (x, f(x), calls)."""
    calls = 0
    while step >= min_step and calls < max_calls:
        moved = False
        for k in range(len(x)):
            for trial in (x[k] - step, x[k] + step):
                t = x.copy()
                t[k] = min(max(trial, 0.0), 1.0)
                if t[k] == x[k]:
                    continue
                vt = f(t)
                calls += 1
                if vt < v - tol:
                    x, v, moved = t, vt, True
                    break
        if not moved:
            step /= 2
    return x, v, calls


def search(f: Callable[[np.ndarray], float], dim: int, ident: Callable[[np.ndarray], object] = tuple, *, seed: int = 0,
           n_random: int = 16, starts: int = 2, step: float = 0.25, min_step: float = 1 / 128, tol: float = 1e-3,
           max_calls: int = 150) -> tuple[np.ndarray, float, list]:
    """The smallest ``f`` found on [0, 1]^dim (see the module text): vertices, centre and ``n_random``
    uniform points (``seed``), then ``compass`` from the ``starts`` best points whose ``ident``
    (a member's identity: points mapping to one member count once) differ. Returns (u, f(u), the
    (u, f) pairs of the first stage)."""
    if dim < 1 or n_random < 0 or starts < 1 or not 0 < min_step <= step:
        raise BagSetError(f"search: dim {dim}, n_random {n_random}, starts {starts}, step {step}, min_step {min_step}: "
                          "need dim >= 1, n_random >= 0, starts >= 1, 0 < min_step <= step")
    pts = [np.array(v, dtype=float) for v in np.array(np.meshgrid(*[[0.0, 1.0]] * dim, indexing="ij")).reshape(dim, -1).T]
    pts += [np.full(dim, 0.5)] + list(np.random.default_rng(seed).random((n_random, dim)))
    first = [(u, f(u)) for u in pts]
    order, seen = [], set()
    for u, v in sorted(first, key=lambda p: p[1]):
        if ident(u) not in seen and np.isfinite(v):
            seen.add(ident(u))
            order.append((u, v))
    if not order:
        return pts[0], math.inf, first
    best_u, best_v = order[0]
    for u, v in order[:starts]:
        x, w, _ = compass(f, u.copy(), v, step, min_step, tol, max_calls)
        if w < best_v:
            best_u, best_v = x, w
    return best_u, best_v, first


def worst_case(members: Members, bag_set: BagSet, band_hz=None, **search_options) -> rf.RobustFlutter:
    """The worst-case flutter speed over ``bag_set`` for the poles of ``band_hz`` (None: every pole)
    as a ``RobustFlutter``: ``delta`` the worst member's ``physical`` values (``modes`` names them),
    ``member`` its ``Configuration``, ``bound`` "upper", ``samples`` (member description, speed)
    of the search's first stage."""
    from rig.model.configurations import Configuration

    def speed(u):
        v = members.flutter(bag_set.configuration(u), band_hz)[0]
        return math.inf if math.isnan(v) else v

    V0, f0 = members.flutter(Configuration(0, "nominal"), band_hz)
    u, v, first = search(speed, bag_set.dim, lambda x: key(bag_set.configuration(x)), **search_options)
    worst = bag_set.configuration(u)
    Vr, fr = members.flutter(worst, band_hz) if math.isfinite(v) else (math.nan, math.nan)
    samples = tuple((describe(bag_set.configuration(x)), s) for x, s in first)
    return rf.RobustFlutter(bag_set.structure, V0, f0, Vr, fr, physical(worst), NAMES, (), "upper", band_hz,
                            members.controller is not None, samples, members.built, worst)


def nominal_inputs(prm) -> tuple:
    """(setup, basis, fit, modes, ranges) a bag-set study starts from: the flutter setup on the
    parameter file's [aero] speed grid (``ironbird.FlutterSetup``), configuration 0's flutter
    modes (``basis``), Roger fit and normal modes, and the configurations' ``sandbag_ranges``;
    ``Members(basis, modes, fit, setup.density, setup.speeds, prm)`` caches the members."""
    import rig
    from rig.aero import ironbird
    from rig.model.configurations import sandbag_ranges

    aero = ironbird.aero_parameters(prm.source)
    speeds = np.linspace(aero["speed_min"], aero["speed_max"], int(aero["speed_count"]))
    setup = ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], speeds)
    a0 = rig.build_article(prm, setup.configuration(0))
    basis, _, fit = setup.aeroelastic(a0)
    return setup, basis, fit, rig.normal_modes(a0.model, a0.qpos_eq), sandbag_ranges(setup.configs)
