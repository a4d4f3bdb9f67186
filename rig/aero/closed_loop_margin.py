"""The closed-loop robust flutter margin of a gain-scheduled suppression law over the bag set.

A suppression law (``rig.aero.suppression``) is redesigned at each tunnel speed, so its closed
loop's poles depend on the airspeed twice: through the plant and through the law designed there.
Lind and Brenner's question with airspeed as a parameter then reads: the lowest speed V at which
some member of the uncertainty set has a growing pole in the rig's sampled loop (hold, command
delay, current loop, ADXL203 filter: ``suppression.closed_loop_poles``, the loop the laws are
designed for and the configurations' predicted closed-loop flutter uses) with the law designed at
V. A loop's closed-loop flutter speed is found on a fixed speed grid (``SPEEDS``) with the law
designed at every grid speed, the first bracketed crossing then either refined by dyadic bisection
(``REFINE_M_S``) with the law designed at every bisection speed (the nominal, the configurations
and the set's worst member) or interpolated linearly in the growth rate between the bracket's two
grid speeds (the search's members and the draws: a bisection needs a synthesis at each new speed,
and the members' crossings spread over the brackets; the
worst member found is then bisected, so the reported worst case is a member's refined speed). The
designs are cached by speed, so members, configurations and draws share them. A speed at which the law has no admissible
design (``suppression.DesignLimitError``) ends that search: the member is then "stable up to" the
last designed speed, a design limit, not a flutter speed. The set's worst member is searched by
``rig.aero.bag_set.search`` over the same set and with the same options as the open loop's margin
(``rig.aero.bag_set.worst_case``), so the answer is a member and an **upper bound** on the set's
worst-case closed-loop flutter speed. To bound its cost a member's scan stops ``CUT_M_S`` above the
lowest crossing found so far (a member above it cannot be the worst; it only changes which
members a second compass start may pass through).

Only laws designed on one model have a family margin in this sense (``LAWS``): FS-Hinf,
FS-Hinf-set, FS-Hinf-nominal and FS-LQG-nominal are designed on configuration 0's model (the robust
two on their design sets, ``rig.aero.robust_suppression``) whatever the sandbags, so a member is a plant the law does not
know. FS-LQG is designed on the tested configuration's own model; over the set it would be the
worst case of a law that knows each member exactly (a performance bound of the design rule, not
robustness to the sandbags), and it is not offered here.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from rig.aero import bag_set, emulation, suppression
from rig.aero.robust_suppression import with_basis
from rig.aero.rfa import RogerRFA
from rig.aero.structure import ModalBasis

LAWS = ("FS-Hinf", "FS-Hinf-set", "FS-Hinf-nominal", "FS-LQG-nominal")
SPEEDS = np.arange(26.0, 70.0 + 1e-9, 1.0)  # m/s: below the open loop's worst case (README) to past the laws' design limits
CUT_M_S = 2.0  # the search's members scanned no further than this above the lowest crossing found (m/s)
REFINE_M_S = 1 / 128  # the bisection's last bracket (m/s), dyadic so that brackets share their designs
CROSSING, UNSTABLE_LOW, DESIGN_LIMIT, STABLE_TOP = ("crossing", "unstable at the grid's lowest speed", "design limit",
                                                     "stable to the grid's top")


class ClosedLoopMarginError(ValueError):
    """A bad input to the closed-loop margin, named before any work."""


@dataclass(frozen=True)
class LoopAero:
    """The tunnel model's face that the suppression loop reads: the retained modes and their Roger fit."""

    basis: ModalBasis
    rfa: RogerRFA


def loop_model(article, basis: ModalBasis, rfa: RogerRFA) -> emulation.EmulationModel:
    """The sampled loop's model of ``article`` on its p-method ``basis``/``rfa`` (the stingers and
    accelerometers of the article itself)."""
    return emulation.build(LoopAero(basis, rfa), article)


class Schedule:
    """speed (m/s) -> the ``name`` law designed there on ``nominal`` (``suppression.scheduled``; the robust
    laws on ``design``, their ``robust_suppression.DesignSet``), cached, a design limit cached as the
    ``DesignLimitError`` it raised; ``designs`` counts the speeds designed at."""

    def __init__(self, name: str, nominal: emulation.EmulationModel, density: float, U=None, design=None):
        if name not in LAWS:
            raise ClosedLoopMarginError(f"controller {name!r}: the closed-loop margin takes one of {', '.join(LAWS)} "
                                        "(laws designed on one model; FS-LQG is designed on each configuration's own)")
        self.name, self.density = name, float(density)
        self._design = suppression.scheduled(name, nominal, nominal, density, U, design=design)
        self._laws: dict[float, object] = {}
        self.designs = 0

    def __call__(self, speed: float):
        speed = float(speed)
        if speed not in self._laws:
            self.designs += 1
            try:
                self._laws[speed] = self._design(speed)
            except suppression.DesignLimitError as exc:
                self._laws[speed] = exc
        law = self._laws[speed]
        if isinstance(law, Exception):
            raise law
        return law


@dataclass(frozen=True)
class Crossing:
    """A loop's closed-loop flutter: ``speed`` (m/s, the first unstable speed of the last bracket,
    or the interpolated zero of the growth rate; nan unless ``status`` is CROSSING or UNSTABLE_LOW),
    ``frequency_hz`` of the growing pole, ``status``, ``top`` (m/s: the highest speed found stable
    below it, nan when unstable at the lowest)."""

    speed: float
    frequency_hz: float
    status: str
    top: float

    @property
    def value(self) -> float:
        """The speed to minimise: inf where no instability was found within the designable range."""
        return self.speed if self.status in (CROSSING, UNSTABLE_LOW) else math.inf


def growth(em: emulation.EmulationModel, schedule: Schedule, speed: float) -> tuple[float, float]:
    """(largest real part 1/s, its frequency Hz) of ``em``'s sampled loop with the law designed at ``speed``."""
    return suppression.growth(suppression.closed_loop_poles(em, speed, schedule.density, schedule(speed)))


def flutter(em: emulation.EmulationModel, schedule: Schedule, speeds=SPEEDS, refine: float | None = REFINE_M_S) -> Crossing:
    """The closed-loop flutter of ``em`` (see the module text): the first grid speed with a
    growing pole, bisected to ``refine`` m/s (None: interpolated); a design limit ends the search."""
    prev = None
    for V in np.asarray(speeds, dtype=float):
        try:
            g, f = growth(em, schedule, V)
        except suppression.DesignLimitError:
            return Crossing(math.nan, math.nan, DESIGN_LIMIT, math.nan if prev is None else prev[0])
        if g > 0:
            if prev is None:
                return Crossing(float(V), f, UNSTABLE_LOW, math.nan)
            (lo, g0), hi = prev, float(V)
            if refine is None:
                return Crossing(lo + (hi - lo) * (-g0) / (g - g0), f, CROSSING, lo)
            while hi - lo > refine:
                mid = 0.5 * (lo + hi)
                try:
                    gm, fm = growth(em, schedule, mid)
                except suppression.DesignLimitError:
                    return Crossing(math.nan, math.nan, DESIGN_LIMIT, lo)
                lo, hi, f = (lo, mid, fm) if gm > 0 else (mid, hi, f)
            return Crossing(hi, f, CROSSING, lo)
        prev = (float(V), g)
    return Crossing(math.nan, math.nan, STABLE_TOP, math.nan if prev is None else prev[0])


@dataclass
class SetMargin:
    """The closed-loop worst case over a ``bag_set.BagSet``: ``nominal`` (configuration 0's loop),
    ``worst`` (the worst member's ``Crossing``), ``member`` its ``Configuration`` (None when no member
    went unstable; ``worst`` bisected), ``members`` evaluated, ``samples`` (description, interpolated
    ``Crossing``) of the first stage."""

    controller: str
    structure: str
    nominal: Crossing
    worst: Crossing
    member: object
    members: int
    samples: list = field(default_factory=list)


def worst_case(members: bag_set.Members, nominal: emulation.EmulationModel, schedule: Schedule, the_set: bag_set.BagSet,
               speeds=SPEEDS, cut_m_s: float | None = CUT_M_S, **search_options) -> SetMargin:
    """The set's worst member for ``schedule``'s law: ``bag_set.search`` on each member's closed-loop
    flutter speed (its matrices on the nominal modes, ``members``, in ``nominal``'s loop channels).
    ``cut_m_s``: a member's scan stops above the lowest crossing found so far plus this (m/s; such
    a member cannot be the worst, and the search takes only improvements), None scans every member
    to the grid's top or its design limit."""
    from rig.model.configurations import Configuration

    seen: dict = {}
    best = [math.inf]
    grid = np.asarray(speeds, dtype=float)

    def crossing(u) -> Crossing:
        config = the_set.configuration(u)
        k = bag_set.key(config)
        if k not in seen:
            upto = grid if cut_m_s is None else grid[grid <= best[0] + cut_m_s + 1.0]
            c = flutter(with_basis(nominal, members.member(config)), schedule, upto, refine=None)
            seen[k] = (config, c)
            best[0] = min(best[0], c.value)
        return seen[k][1]

    c0 = flutter(with_basis(nominal, members.member(Configuration(0, "nominal"))), schedule, speeds)
    u, v, first = bag_set.search(lambda x: crossing(x).value, the_set.dim, lambda x: bag_set.key(the_set.configuration(x)),
                                 **search_options)
    samples = [(bag_set.describe(the_set.configuration(x)), crossing(x)) for x, _ in first]
    if math.isfinite(v):
        worst = the_set.configuration(u)
        refined = flutter(with_basis(nominal, members.member(worst)), schedule, speeds)
        return SetMargin(schedule.name, the_set.structure, c0, refined, worst, len(seen), samples)
    # No member unstable within the designable range: the margin is the lowest top reached.
    low = min(seen.values(), key=lambda p: (p[1].top if math.isfinite(p[1].top) else math.inf))
    return SetMargin(schedule.name, the_set.structure, c0, low[1], None, len(seen), samples)


def check_controllers(names) -> tuple[str, ...]:
    """The closed-loop margin's controller names, refused (naming the bad one) unless each is one of ``LAWS``."""
    names = tuple(names)
    bad = [n for n in names if n not in LAWS]
    if bad or len(set(names)) != len(names):
        raise ClosedLoopMarginError(f"controllers {list(names)}: the closed-loop margin takes distinct names among "
                                    f"{', '.join(LAWS)} (unknown: {bad}; FS-LQG is designed on each configuration's own model)")
    return names

