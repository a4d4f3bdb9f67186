"""The closed-loop robust flutter margin beside the open loop's (``ironbird montecarlo --wind-tunnel
--controllers ...``): per suppression law (``rig.aero.closed_loop_margin.LAWS``) the worst case over
the ``bag-set`` set (both structures of the open loop's margin), each configuration's closed-loop
flutter on its own model and on the nominal modes, and each draw's, all in the rig's sampled loop
with the law designed at each speed (``rig.aero.closed_loop_margin``; the draws' crossings
interpolated between grid speeds, as the search's members, the configurations' bisected).

A configuration or member "stable up to" a design limit or the grid's top has its flutter speed
above that speed: a bound, not a crossing. The target's clauses are judged on what is known: at or
below every configuration (a bound above the robust speed counts as above it), and within 10 % of
the lowest configuration (undetermined, empty, when the lowest configuration is only a bound that
the 10 % line does not decide).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from rig.aero import bag_set, closed_loop_margin as clm

ROBUST_HEADER = ("controller", "uncertainty", "structure", "bound", "nominal_speed_m_s", "nominal_frequency_hz", "nominal_status",
                 "nominal_top_speed_m_s", "robust_speed_m_s", "robust_frequency_hz", "robust_status", "robust_top_speed_m_s",
                 "worst_member", "members_evaluated", "designs", "lowest_configuration", "lowest_configuration_speed_m_s",
                 "lowest_configuration_status", "robust_below_lowest_pct", "at_or_below_every_configuration",
                 "within_10pct_of_lowest", "fraction_draws_below_robust", "open_loop_robust_speed_m_s")
CONFIG_HEADER = ("config", "controller", "flutter_speed_m_s", "flutter_frequency_hz", "status", "top_speed_m_s",
                 "nominal_modes_flutter_speed_m_s", "nominal_modes_status")
DRAW_HEADER = ("draw", "controller", "flutter_speed_m_s", "flutter_frequency_hz", "status", "top_speed_m_s", "stable_at_speed")
PERCENTILES = (0, 5, 50, 95, 100)
SUMMARY_HEADER = ("controller", "draws", "speed_m_s", "fraction_stable_at_speed", "no_instability_found",
                  *(f"p{q}_flutter_speed_m_s" for q in PERCENTILES), "robust_independent_speed_m_s")


@dataclass
class ClosedLoop:
    """The work of one run: ``schedules`` {law: ``Schedule``} on configuration 0's loop ``nominal``,
    ``members`` (``bag_set.Members``), rows as they are made."""

    schedules: dict
    nominal: object
    members: bag_set.Members
    speed: float
    config_rows: list = field(default_factory=list)
    draw_rows: list = field(default_factory=list)
    margins: dict = field(default_factory=dict)

    @classmethod
    def start(cls, laws, article0, basis0, fit0, members: bag_set.Members, density: float, speed: float, configs):
        """``configs`` the configurations whose bags span the set (FS-Hinf-set's design set's vertices)."""
        from rig.aero.robust_suppression import design_set
        from rig.aero.suppression import ROBUST_NAMES

        nominal = clm.loop_model(article0, basis0, fit0)
        return cls({n: clm.Schedule(n, nominal, density, design=design_set(members.params, configs, nominal, name=n)
                                    if n in ROBUST_NAMES else None) for n in laws}, nominal, members, speed)

    def configuration(self, cid: int, config, article, basis, fit) -> None:
        """Rows of configuration ``cid`` on its own model and as a member on the nominal modes."""
        own = clm.loop_model(article, basis, fit)
        on_nominal = clm.with_basis(self.nominal, self.members.member(config))
        for name, sch in self.schedules.items():
            c, n = clm.flutter(own, sch), clm.flutter(on_nominal, sch)
            self.config_rows.append((cid, name, c.speed, c.frequency_hz, c.status, c.top, n.speed, n.status))

    def draw(self, i: int, article, basis, fit) -> None:
        own = clm.loop_model(article, basis, fit)
        for name, sch in self.schedules.items():
            c = clm.flutter(own, sch, refine=None)  # interpolated, as the search's members
            try:
                stable = bool(clm.growth(own, sch, self.speed)[0] <= 0)
            except clm.suppression.DesignLimitError:
                stable = ""  # no law at that speed
            self.draw_rows.append((i, name, c.speed, c.frequency_hz, c.status, c.top, stable))

    def search(self, the_sets: dict, **search_options) -> None:
        """The worst case for every law and structure (``the_sets`` {structure: ``bag_set.BagSet``})."""
        for name, sch in self.schedules.items():
            for s, the_set in the_sets.items():
                self.margins[(name, s)] = clm.worst_case(self.members, self.nominal, sch, the_set, **search_options)


def _known(r) -> tuple[float, bool]:
    """(speed, exact) of a configuration row: a crossing's speed, or the top a bound's flutter lies above."""
    exact = r[4] in (clm.CROSSING, clm.UNSTABLE_LOW)
    return (r[2] if exact else r[5]), exact


def judged(v: float, rows) -> tuple:
    """(lowest config, its speed (nan for a bound), its status, pct below, at or below every
    configuration, within 10 % of the lowest) of a robust speed ``v`` (nan when no member went
    unstable) against configuration ``rows`` (CONFIG_HEADER); "" where the bounds do not decide."""
    r = min(rows, key=lambda r: _known(r)[0])
    known, exact = _known(r)
    lv = known if exact else math.nan
    if not math.isfinite(v):
        return r[0], lv, r[4], math.nan, "", ""
    below = [v <= _known(q)[0] for q in rows]
    every = True if all(below) else (False if any(not b and _known(q)[1] for b, q in zip(below, rows)) else "")
    if exact:
        return r[0], lv, r[4], 100 * (lv - v) / lv, every, bool(abs(v - lv) <= 0.1 * lv)
    # the lowest is a bound (its flutter above ``known``): v < 0.9 known is outside 10 % whatever it is
    return r[0], lv, r[4], math.nan, every, (False if v < 0.9 * known else "")


def rows(cl: ClosedLoop, open_loop: dict) -> tuple[list, list]:
    """(ROBUST_HEADER rows, SUMMARY_HEADER rows); ``open_loop`` {structure: the open loop's first-instability RobustFlutter}."""
    robust, summary = [], []
    for name, sch in cl.schedules.items():
        cfg = [r for r in cl.config_rows if r[1] == name]
        draws = [r for r in cl.draw_rows if r[1] == name]
        found = np.array([r[2] for r in draws if r[4] in (clm.CROSSING, clm.UNSTABLE_LOW)], dtype=float)
        for (law, s), m in cl.margins.items():
            if law != name:
                continue
            w, n = m.worst, m.nominal
            v = w.value if math.isfinite(w.value) else math.nan
            member = bag_set.describe(m.member) if m.member is not None else ""
            frac = float(np.mean(found < v)) if draws and math.isfinite(v) else ""
            ol = open_loop.get(s)
            robust.append([name, "bag-set", s, "upper", n.speed, n.frequency_hz, n.status, n.top, w.speed, w.frequency_hz,
                           w.status, w.top, member, m.members, sch.designs, *judged(v, cfg), frac,
                           ol.robust_speed if ol is not None else math.nan])
        stable = [r[6] for r in draws if r[6] != ""]
        pcts = [float(np.percentile(found, q)) for q in PERCENTILES] if found.size else [""] * len(PERCENTILES)
        ind = cl.margins.get((name, "independent"))
        summary.append([name, len(draws), cl.speed, float(np.mean(stable)) if stable else "", len(draws) - found.size, *pcts,
                        ind.worst.value if ind is not None and math.isfinite(ind.worst.value) else math.nan])
    return robust, summary
