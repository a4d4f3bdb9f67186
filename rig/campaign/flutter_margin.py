"""The robust flutter margin against the real configurations and random sandbag draws
(``ironbird montecarlo --wind-tunnel``).

The margin (``rig.aero.robust_flutter``) is computed on the nominal article (configuration 0, the
thesis's nominal: no sandbags) with the uncertainty of ``[uncertainty] flutter_margin_U``: "bags"
(``rig.aero.bag_flutter``: the two wings' bags' mass, damping and stiffness matrices on the nominal
flutter modes, fitted by the thesis's rule; delta in [0, 1] per wing), "bag-set" (``rig.aero.bag_set``:
the set of loadings the draws come from, one bag per wing within the configurations' ranges, each
member's own matrices on the nominal modes; its worst case searched, an upper bound), or a frequency-only U
(``rig.analysis.mode_uncertainty.flutter_table``: "twin", the thesis's measured U on the six table
modes and the same definition fitted on the twin's survey to the six suspension modes; or
"thesis", the table modes only), written to flutter_uncertainty.csv, for two
instabilities: ``first`` (every pole: the suspended article's first instability, what the
virtual wind tunnel meets) and ``wing`` (poles above 2 Hz: the wings' torsion-bending flutter).
Each configuration and each draw gets the p-method on its own model (``rfa.p_sweep``, the
``ironbird flutter`` p-rfa rows), and beside it (``nominal_modes_flutter_speed_m_s``) its own
structural matrices on the nominal's modes and aerodynamics (``bag_flutter.on_nominal_modes``: how
well the bag family's representation reproduces it). Draws come from the Monte Carlo's sandbag sampler
(``random_configurations``), seeded by ``draw_seed``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rig.aero import bag_flutter, bag_set, robust_flutter as rf
from rig.aero.rfa import p_sweep
from rig.analysis.mode_uncertainty import FLUTTER_RULES, TABLE_HEADER
from rig.tables import write_csv

INSTABILITIES = {"first": None, "wing": rf.WING_BAND_HZ}
PERCENTILES = (0, 5, 25, 50, 75, 95, 100)
CONFIG_HEADER = ("config", "instability", "flutter_speed_m_s", "flutter_frequency_hz", "critical_mode", "fitted_delta",
                 "family_flutter_speed_m_s", "nominal_modes_flutter_speed_m_s")
DRAW_HEADER = ("draw", "left_mass_kg", "left_span_m", "left_chord_fraction", "right_mass_kg", "right_span_m", "right_chord_fraction",
               "instability", "flutter_speed_m_s", "flutter_frequency_hz", "critical_mode", "stable_at_speed")
ROBUST_HEADER = ("instability", "uncertainty", "structure", "bound", "nominal_speed_m_s", "nominal_frequency_hz", "robust_speed_m_s",
                 "robust_frequency_hz", "delta", "lowest_configuration", "lowest_configuration_speed_m_s",
                 "robust_below_lowest_pct", "at_or_below_every_configuration", "within_10pct_of_lowest",
                 "fraction_draws_below_robust", "worst_member")
SUMMARY_HEADER = ("instability", "draws", "speed_m_s", "fraction_stable_at_speed", "no_instability_in_range",
                  *(f"p{q}_flutter_speed_m_s" for q in PERCENTILES), "nominal_speed_m_s", "robust_repeated_speed_m_s",
                  "robust_independent_speed_m_s")


class FlutterMonteCarloError(ValueError):
    """A bad input to the flutter Monte Carlo, named before any work."""


@dataclass(kw_only=True)
class FlutterMonteCarloSpec:
    """``samples`` draws (``draw_seed``); stability judged at ``speed`` (m/s); files under ``out``.
    ``config_ids``: the real configurations checked; ``structures`` of the robust margin;
    ``parameters``/``configurations`` files (default the model's); ``speeds`` the scan grid (m/s,
    default the [aero] table's); ``uncertainty`` the margin's U rule (``mode_uncertainty.FLUTTER_RULES``,
    default the parameter file's ``[uncertainty] flutter_margin_U``); ``search_seed`` the ``bag-set``
    search's random points (``rig.aero.bag_set.search``)."""

    out: Path
    samples: int
    speed: float
    draw_seed: int = 0
    config_ids: tuple[int, ...] = (0, 1, 2, 3, 4, 5, 6)
    structures: tuple[str, ...] = rf.STRUCTURES
    parameters: Path | None = None
    configurations: Path | None = None
    speeds: np.ndarray | None = None
    uncertainty: str | None = None
    search_seed: int = 0
    controllers: tuple[str, ...] = ()


@dataclass
class FlutterMonteCarloResult:
    spec: FlutterMonteCarloSpec
    configurations: list[tuple]  # CONFIG_HEADER
    draws: list[tuple]  # DRAW_HEADER
    robust: dict  # {(instability, structure): RobustFlutter}
    robust_rows: list[list]  # ROBUST_HEADER
    uncertainty: list[tuple]  # mode_uncertainty.TABLE_HEADER: the margin's U (bag_set.SET_HEADER: its ranges)
    summary: list[list]  # SUMMARY_HEADER
    files: list[Path]
    closed_loop: object = None  # flutter_margin_closed_loop.ClosedLoop, with ``controllers``
    closed_rows: list = None  # flutter_margin_closed_loop.ROBUST_HEADER
    closed_summary: list = None  # flutter_margin_closed_loop.SUMMARY_HEADER


def first_crossings(sweep) -> dict[str, tuple]:
    """{instability: (speed m/s, frequency Hz, mode name)} of one p-method sweep (nan where none)."""
    out = {}
    for name, band in INSTABILITIES.items():
        c = next((c for c in sweep.crossings if band is None or band[0] <= c.frequency_hz <= band[1]), None)
        out[name] = (c.speed, c.frequency_hz, c.name) if c else (math.nan, math.nan, "")
    return out


def _check(spec: FlutterMonteCarloSpec, speeds: np.ndarray) -> None:
    from rig.model.reference import CONFIG_IDS

    if not math.isfinite(spec.speed) or not speeds[0] < spec.speed <= speeds[-1]:
        raise FlutterMonteCarloError(f"--speed {spec.speed!r} m/s: must lie inside the scanned speeds "
                                     f"({speeds[0]:g} to {speeds[-1]:g} m/s)")
    if int(spec.samples) != spec.samples or spec.samples < 1:
        raise FlutterMonteCarloError(f"--samples {spec.samples!r}: expected a positive integer")
    bad = [c for c in spec.config_ids if c not in CONFIG_IDS] + [s for s in spec.structures if s not in rf.STRUCTURES]
    if spec.uncertainty not in (None, *FLUTTER_RULES):
        raise FlutterMonteCarloError(f"uncertainty {spec.uncertainty!r}: expected one of {FLUTTER_RULES}")
    if bad or 0 not in spec.config_ids:
        raise FlutterMonteCarloError(f"configurations {spec.config_ids} / structures {spec.structures}: unknown {bad}, "
                                     "or configuration 0 (the margin's nominal) missing")
    if spec.controllers:
        from rig.aero.closed_loop_margin import check_controllers

        check_controllers(spec.controllers)


def _set_margins(spec, setup, members: bag_set.Members) -> tuple[dict, list[tuple]]:
    """({(instability, structure): RobustFlutter}, SET_HEADER rows) of the ``bag-set`` rule on
    ``members`` (configuration 0's modes and fit), the set over the configurations' ``sandbag_ranges``."""
    sets = _sets(spec, setup, members.params)
    robust = {(name, s): bag_set.worst_case(members, sets[s], band, seed=spec.search_seed)
              for name, band in INSTABILITIES.items() for s in spec.structures}
    return robust, bag_set.BagSet(sets[spec.structures[0]].ranges, members.params).rows()


def _sets(spec, setup, prm) -> dict:
    """{structure: ``bag_set.BagSet``} over the configurations' ``sandbag_ranges``."""
    from rig.model.configurations import sandbag_ranges

    ranges = sandbag_ranges(setup.configs)
    return {s: bag_set.BagSet(ranges, prm, s) for s in spec.structures}


def bag_delta(surveyed, config: int) -> float:
    """The thesis's delta = tau / tau_max of ``config`` over the surveyed configurations."""
    return surveyed[config].moment_kg_m / max(s.moment_kg_m for s in surveyed.values())


def fitted_delta(nominal, basis, U) -> float:
    """The delta that best explains ``basis``'s frequencies of the uncertain modes against ``nominal``'s (least
    squares, ``rig.analysis.robustness.fitted_delta``): where the frequency-only family puts a configuration."""
    from rig.analysis.robustness import fitted_delta as fit

    names = [n for n in U if n in nominal.names and n in basis.names]
    f = [basis.frequencies_hz[basis.names.index(n)] for n in names]
    f0 = [nominal.frequencies_hz[nominal.names.index(n)] for n in names]
    return fit(np.array(f), np.array(f0), np.array([U[n] for n in names]))


def _blank_nan(rows):
    """An empty cell where there is no value (no instability in the scanned range)."""
    return [["" if isinstance(v, float) and not math.isfinite(v) else v for v in r] for r in rows]


def _percentile_rank(values: np.ndarray, v: float) -> float | str:
    return float(np.mean(values < v)) if values.size and math.isfinite(v) else ""


def run_flutter_montecarlo(spec: FlutterMonteCarloSpec, progress=None) -> FlutterMonteCarloResult:
    """The robust margins, the configurations' and the draws' flutter; writes flutter_configurations.csv,
    robust_flutter.csv, flutter_uncertainty.csv (the margin's U), montecarlo_flutter.csv (per draw and
    instability) and montecarlo_flutter_summary.csv under ``spec.out``."""
    import rig
    from rig.aero import ironbird
    from rig.analysis import mode_uncertainty
    from rig.model import params as pm
    from rig.model.configurations import random_configurations

    prm = pm.load(spec.parameters) if spec.parameters else pm.load()
    aero = ironbird.aero_parameters(prm.source)
    speeds = (np.linspace(aero["speed_min"], aero["speed_max"], int(aero["speed_count"])) if spec.speeds is None
              else np.asarray(spec.speeds, dtype=float))
    _check(spec, speeds)
    rule = spec.uncertainty or mode_uncertainty.flutter_rule(prm.source)
    if spec.controllers and rule != "bag-set":
        raise FlutterMonteCarloError(f"--controllers {','.join(spec.controllers)}: the closed-loop margin is over the "
                                     f"bag-set set; uncertainty {rule!r} has no closed-loop margin here")
    setup = ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], speeds, spec.configurations)
    draws = random_configurations(setup.configs, prm, spec.samples, spec.draw_seed)
    say = progress or (lambda text: None)

    surveyed = mode_uncertainty.survey(spec.parameters, spec.configurations)
    if rule not in mode_uncertainty.U_RULES:
        u_rows = []  # the bag family's rows come with configuration 0's flutter modes
    else:
        u_rows = mode_uncertainty.flutter_table(surveyed, rule)
        U = mode_uncertainty.flutter_U(u_rows)
    cfg_rows, robust, family, closed = [], {}, {}, None
    for cid in sorted(spec.config_ids):  # 0 first: the family's nominal
        article = rig.build_article(prm, setup.configuration(cid))
        basis, _, fit = setup.aeroelastic(article)
        if cid == 0:
            basis0, fit0 = basis, fit
            if rule == "bag-set":
                members = bag_set.Members(basis, surveyed[0].modes, fit, setup.density, setup.speeds, prm)
                robust, u_rows = _set_margins(spec, setup, members)
                if spec.controllers:
                    from rig.campaign.flutter_margin_closed_loop import ClosedLoop

                    closed = ClosedLoop.start(spec.controllers, article, basis, fit, members, setup.density, spec.speed,
                                                      setup.configs)
            else:
                if rule == "bags":
                    U = bag_flutter.bag_family(surveyed, basis, prm)
                    u_rows = bag_flutter.table_rows(U)
                family = {name: rf.Problem(basis, fit, setup.density, speeds, U, band_hz=band) for name, band in INSTABILITIES.items()}
                for name, band in INSTABILITIES.items():
                    for s in spec.structures:
                        robust[(name, s)] = rf.robust_flutter_speed(basis, fit, setup.density, speeds, U, structure=s, band_hz=band)
        delta = (bag_delta(surveyed, cid) if rule == "bags" else math.nan if rule == "bag-set"
                 else fitted_delta(family["first"].basis, basis, U))
        own = bag_flutter.on_nominal_modes(basis0, surveyed[cid].modes, surveyed[0].modes) if cid in surveyed else None
        for name, (v, f, mode) in first_crossings(p_sweep(basis, fit, setup.density, speeds)).items():
            check = (rf.Problem(own, fit0, setup.density, speeds, {own.names[0]: 0.0}, band_hz=INSTABILITIES[name]).flutter_speed(0.0)[0]
                     if own is not None else math.nan)
            fam = check if rule == "bag-set" else family[name].flutter_speed(delta)[0]  # a configuration is a member of the set
            cfg_rows.append((cid, name, v, f, mode, delta, fam, check))
        say(f"configuration {cid}: " + ", ".join(f"{r[1]} {r[2]:.2f} m/s" for r in cfg_rows[-2:]))
        if closed is not None:
            closed.configuration(cid, setup.configuration(cid), article, basis, fit)
            say(f"configuration {cid} closed loop: " + ", ".join(f"{r[1]} {r[2]:.2f} m/s ({r[4]}, top {r[5]:.2f})"
                                                                 for r in closed.config_rows[-len(spec.controllers):]))

    draw_rows = []
    for i, cfg in enumerate(draws):
        article = rig.build_article(prm, cfg)
        basis, _, fit = setup.aeroelastic(article)
        if closed is not None:
            closed.draw(i, article, basis, fit)
        bags = {b.wing: b for b in cfg.sandbags}
        where = [x for w in ("left", "right") for x in ((bags[w].mass, bags[w].span, bags[w].chord_fraction) if w in bags else (0.0, "", ""))]
        for name, (v, f, mode) in first_crossings(p_sweep(basis, fit, setup.density, speeds)).items():
            draw_rows.append((i, *where, name, v, f, mode, bool(not v <= spec.speed)))
        say(f"draw {i + 1}/{len(draws)}: " + ", ".join(f"{r[7]} {r[8]:.2f} m/s" for r in draw_rows[-2:]))

    robust_rows, summary = [], []
    for name in INSTABILITIES:
        cfg_v = {r[0]: r[2] for r in cfg_rows if r[1] == name and math.isfinite(r[2])}
        low = min(cfg_v, key=cfg_v.get) if cfg_v else ""
        vals = np.array([r[8] for r in draw_rows if r[7] == name], dtype=float)
        found = vals[np.isfinite(vals)]
        for s in spec.structures:
            r = robust[(name, s)]
            lv = cfg_v.get(low, math.nan)
            delta = r.delta if isinstance(r.delta, float) else " ".join(f"{d:g}" for d in r.delta)
            member = bag_set.describe(r.member) if r.member is not None else ""
            robust_rows.append([name, rule, s, r.bound, r.nominal_speed, r.nominal_frequency_hz, r.robust_speed, r.robust_frequency_hz, delta,
                                low, lv, 100 * (lv - r.robust_speed) / lv, bool(all(r.robust_speed <= v for v in cfg_v.values())),
                                bool(abs(r.robust_speed - lv) <= 0.1 * lv), _percentile_rank(found, r.robust_speed), member])
        stable = [r[11] for r in draw_rows if r[7] == name]
        pcts = [float(np.percentile(found, q)) for q in PERCENTILES] if found.size else [""] * len(PERCENTILES)
        rob = [robust[(name, s)].robust_speed if (name, s) in robust else "" for s in rf.STRUCTURES]
        summary.append([name, len(vals), spec.speed, float(np.mean(stable)), int(vals.size - found.size), *pcts,
                        robust[(name, spec.structures[0])].nominal_speed, *rob])
    tables = [("flutter_configurations.csv", CONFIG_HEADER, cfg_rows), ("robust_flutter.csv", ROBUST_HEADER, robust_rows),
              ("flutter_uncertainty.csv", bag_set.SET_HEADER if rule == "bag-set" else TABLE_HEADER, u_rows),
              ("montecarlo_flutter.csv", DRAW_HEADER, draw_rows), ("montecarlo_flutter_summary.csv", SUMMARY_HEADER, summary)]
    closed_rows = closed_summary = None
    if closed is not None:
        from rig.campaign import flutter_margin_closed_loop as fc

        say(f"closed-loop margins: {', '.join(spec.controllers)} over the bag set ({', '.join(spec.structures)})")
        closed.search(_sets(spec, setup, prm), seed=spec.search_seed)
        closed_rows, closed_summary = fc.rows(closed, {s: robust[("first", s)] for s in spec.structures})
        tables += [("flutter_configurations_closed_loop.csv", fc.CONFIG_HEADER, closed.config_rows),
                   ("robust_flutter_closed_loop.csv", fc.ROBUST_HEADER, closed_rows),
                   ("montecarlo_flutter_closed_loop.csv", fc.DRAW_HEADER, closed.draw_rows),
                   ("montecarlo_flutter_closed_loop_summary.csv", fc.SUMMARY_HEADER, closed_summary)]
    out = Path(spec.out)
    files = [write_csv(out / name, header, _blank_nan(rows)) for name, header, rows in tables]
    return FlutterMonteCarloResult(spec, cfg_rows, draw_rows, robust, robust_rows, u_rows, summary, files, closed, closed_rows,
                                   closed_summary)
