"""Robustness of the suite's designs, and the analysis's prediction checked on the rig.

Each design is analysed twice (``robustness.csv``, ``evaluated_on``): on its reduced design model in
continuous time (the thesis's analysis) and on the rig's full linear model in its sampled loop;
multiplicative, modal-delta (with where each margin ends), exact mu and disk margins. A third set of
rows (``evaluated_on`` = rig-bags, ``family`` = the configuration) sweeps each configuration's sandbags
onto the nominal article (``rig.analysis.bag_family``: mass and inertia, the modes re-solved) in the
same sampled loop: robust stability only, where it ends. The rig check
predicts each configuration's closed-loop stability from the nominal analysis and compares it with
the configuration's own sampled loop and a closed-loop run (``rig_check.csv``, ``robustness.md``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from tqdm import tqdm

from rig.analysis import bag_family, lft, mode_uncertainty, robustness, sampled_robustness
from rig.controllers import suite
from rig.io import atomic_write_text
from rig.model.reference import CONFIG_IDS, MODE_NAMES
from rig.tables import markdown, write_csv

HEADER = ("controller", "rs_mult_pct", "rp_mult_pct", "rs_modal_pct", "rp_modal_pct", "evaluated_on", "mu_margin_pct",
          "delta_minus", "delta_plus", "dm_input", "dgm_input_db", "dpm_input_deg", "dm_output", "dgm_output_db", "dpm_output_deg",
          "rs_modal_limit", "rs_modal_hz", "rs_modal_mode", "rp_modal_limit", "rp_modal_hz", "rp_modal_mode", "family",
          "family_delta_max")
MODAL_FAMILY = "modal delta"  # the ``family`` of the design and rig rows: the thesis's U, frequencies only
BAG_HEADER = ("controller",) + tuple(f"cfg{c}" for c in CONFIG_IDS[1:])
CHECK_HEADER = ("controller", "config", "delta_fit", "predicted_stable", "rig_linear_stable", "rig_loop_spectral_radius",
                "rig_loop_worst_hz", "rig_run_status", "rig_run_growth", "rig_stable", "predicted_least_damped_hz",
                "predicted_least_damping", "rig_least_damped_hz", "rig_least_damping")

SHOWN = HEADER[:9] + HEADER[15:21]


def _failure_columns(f) -> tuple:
    return (f.limit, "" if not np.isfinite(f.frequency_hz) else round(f.frequency_hz, 2), f.mode)


def analyse(design, plant, evaluated_on: str, U: dict[str, float] | None = None) -> tuple[tuple, sampled_robustness.SampledMargins]:
    """One robustness.csv row: ``design`` rows on the reduced design model in continuous time
    (the thesis's analysis, the measured U); ``rig`` rows on the rig's full linear model in its
    sampled loop, with ``U`` (``mode_uncertainty.rig_U``: the out-of-table modes' too; None: the
    measured U on the table modes alone)."""
    U = lft.measured_U(MODE_NAMES) if U is None or evaluated_on == "design" else U
    P = plant.ss()
    rs, rp = robustness.multiplicative(P, design.K)
    if evaluated_on == "design":
        mg = sampled_robustness.continuous_sweep(plant, design.K, U)
        mu = robustness.mu_margin_pct(plant, design.K, U)
    else:
        mg = sampled_robustness.sampled_sweep(plant, design.discrete(), U)
        mu = 100.0 * mg.rs.delta  # one real scalar: the sweep's crossing is the exact mu margin
    dm = robustness.disk_margins(P, design.K)
    row = (design.name, rs, rp, 100 * mg.rs.delta, 100 * mg.rp.delta, evaluated_on, mu, -mg.rs_minus.delta, mg.rs_plus.delta,
           dm["dm_input"], dm["dgm_input_db"], dm["dpm_input_deg"], dm["dm_output"], dm["dgm_output_db"], dm["dpm_output_deg"],
           *_failure_columns(mg.rs), *_failure_columns(mg.rp), MODAL_FAMILY, "")
    return row, mg


def bag_rows(design, families: dict) -> list[tuple]:
    """The rig-bags rows of ``design``: per configuration's sandbag family (``bag_family.families``) the
    first delta (fraction of the configuration's bag masses) where the sampled loop goes unstable, or
    the family's end; the margins that belong to the nominal plant are left empty."""
    dc, rows = design.discrete(), []
    for c, fam in families.items():
        f = bag_family.stability_sweep(fam, dc)
        rows.append((design.name, "", "", 100 * f.delta, "", "rig-bags", "", "", f.delta, *[""] * 6,
                     *_failure_columns(f), "not evaluated", "", "", f"cfg{c} bags", fam.delta_max))
    return rows


def bag_table(rows: list[tuple]) -> str:
    """Markdown: per controller and configuration, where its sandbag family ends (percent of the bags)."""
    cell = {(r[0], r[21]): (f"instability at {r[3]:.1f} % ({r[16]} Hz, {r[17]})" if r[15] == sampled_robustness.INSTABILITY
                            else f"{r[15]} at {r[3]:.1f} %") for r in rows if r[5] == "rig-bags"}
    names = list(dict.fromkeys(r[0] for r in rows if r[5] == "rig-bags"))
    return markdown(BAG_HEADER, [(n, *[cell.get((n, f"{h} bags"), "") for h in BAG_HEADER[1:]]) for n in names])


def rig_check(designs, margins, nominal_full, surveyed: dict, U: dict[str, float], seconds: float = 8.0,
              seed: int = 0) -> list[tuple]:
    """Each controller on each sandbag configuration (``surveyed``: ``mode_uncertainty.survey``):
    fitted delta (the measured U over the design's table modes), the prediction (from the nominal
    sampled-loop analysis with the family's ``U``), the configuration's own sampled loop, and a
    closed-loop run's verdict."""
    from rig.analysis import modal_model

    rows = []
    nominal = None
    for c in tqdm(CONFIG_IDS, desc="rig check", unit="config"):
        article, modes = surveyed[c].article, surveyed[c].modes
        full = modal_model.rig_model(article, modes)
        f = modal_model.analytic_model(article, modes)
        nominal = f if c == 0 else nominal
        for d in designs:
            names = list(d.model.names)
            Ud = np.array([lft.measured_U(names)[n] for n in names])
            delta = robustness.fitted_delta(f.select(names).frequencies_hz, nominal.select(names).frequencies_hz, Ud)
            dc = d.discrete()
            pred = sampled_robustness.predict(nominal_full, dc, U, margins[d.name], delta)
            z = np.linalg.eigvals(robustness.rig_loop_A(full, dc))
            rho, f_worst = robustness.largest_pole(z, dc.dt)
            f_rig, z_rig = sampled_robustness.least_damped(z, dc.dt)
            v = sampled_robustness.rig_verdict(article, dc, seconds, seed=seed + c)
            rows.append((d.name, c, delta, pred.stable, rho < 1, f"{rho:.7f}", f_worst, v.status, v.growth, v.stable,
                         pred.frequency_hz, pred.damping_ratio, f_rig, z_rig))
    return rows


def confusion(check) -> tuple[str, list[tuple]]:
    """Markdown confusion matrix of predicted_stable against rig_stable, and the disagreements."""
    cell = lambda p, r: sum(1 for row in check if row[3] == p and row[9] == r)  # noqa: E731
    text = markdown(("predicted \\ rig", "rig stable", "rig unstable"),
                    [("stable", cell(True, True), cell(True, False)), ("unstable", cell(False, True), cell(False, False))])
    return text, [row for row in check if row[3] != row[9]]


@dataclass
class Assessment:
    rows: list[tuple]  # HEADER
    check: list[tuple] = field(default_factory=list)  # CHECK_HEADER (empty without the rig check)
    failed: dict = field(default_factory=dict)  # name -> cause of a failed design
    matrix: str = ""  # the confusion matrix, Markdown

    def table(self) -> str:
        """The design and rig rows (``bag_table``: the rig-bags rows)."""
        return markdown(SHOWN, [r[:9] + r[15:21] for r in self.rows if r[5] != "rig-bags"], digits=1)

    def bags(self) -> str:
        return bag_table(self.rows)


def assess_suite(model, full, names, out: Path, *, source: str, check: bool = True, rig_seconds: float = 8.0, seed: int = 0,
                 parameters=None, configurations_file=None, plots: bool = True) -> Assessment:
    """Design ``names`` on ``model``, analyse each on it and on the rig's full model ``full``, write
    DIR/robustness.csv, robustness.md, mu.png and (``check``) rig_check.csv."""
    if not rig_seconds >= 6:
        raise ValueError(f"rig check runs of {rig_seconds} s: must be at least 6 s (three 2 s windows)")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    made, failed = suite.design_all(names, model)
    surveyed = mode_uncertainty.survey(parameters, configurations_file)
    coefficients = mode_uncertainty.coefficient_table(surveyed, mode_uncertainty.max_hz(parameters))
    U_rig = {r[0]: r[2] for r in coefficients}
    families = bag_family.families(surveyed, parameters)
    rows, designs, margins, mus = [], [], {}, {}
    for name in tqdm([n for n in names if n in made], desc="robustness", unit="controller"):
        d = made[name]
        designs.append(d)
        rows.append(analyse(d, d.model, "design")[0])
        row, margins[name] = analyse(d, full, "rig", U_rig)
        rows.append(row)
        rows.extend(bag_rows(d, families))
        mus[name] = robustness.mu_repeated_real(d.model, d.K, lft.measured_U(d.model.names))
    write_csv(out / "robustness.csv", HEADER, rows)
    write_csv(out / "modal_uncertainty.csv", mode_uncertainty.TABLE_HEADER, coefficients)
    result = Assessment(rows, failed=failed)
    md = (f"# Robustness of the controllers designed on the {source} model\n\n"
          "Percent of a unit modal delta (measured U) or of the 20 % multiplicative level admitted. "
          "`design`: the reduced design model in continuous time (the thesis's analysis); `rig`: every mode of the "
          "linearised nominal article in the rig's sampled loop (held input, 0.25 ms delay, amplifier, ADXL203 "
          "filter), the measured U on the table modes and the twin's own U on the elastic out-of-table modes "
          "below the sensor band (table below, `modal_uncertainty.csv`). `*_limit`: `instability` (or `performance`) where the "
          "criterion fails, at `*_hz` in `*_mode`; `sweep limit` where the family ends (a mode's stiffness "
          "1 + 2 U delta reaching zero, or 500 %) with the criterion still met: a bound, not a found margin. "
          "On the rig rows `mu_margin_pct` is the sweep's: for one real scalar delta the first crossing of the "
          "unit circle is the exact mu margin.\n\n"
          + result.table()
          + "\n## The rig family's modal uncertainty\n\nU per unit delta (delta = tau / tau_max, the thesis's "
          "normalisation). `U_twin_fit`: the thesis's regression on the twin's survey of the seven configurations "
          "(on the table modes, its check against the measured U).\n\n"
          + markdown(mode_uncertainty.TABLE_HEADER, coefficients, digits=4)
          + "\n## The sandbag families\n\nEach configuration's sandbags put on the nominal article at delta times "
          "their mass (mass and inertia at their places, the bags' weight's stiffness, the modes re-solved, the modal "
          "dampers re-tuned as the builder does; about the nominal equilibrium): delta = 1 is the configuration. Swept "
          "in the rig's sampled loop from 0 to delta_max (the configurations' largest added-mass moment, "
          "`[uncertainty] bag_family_max_moment`): where the loop goes unstable, or `sweep limit` at delta_max. "
          "`robustness.csv` rows `evaluated_on` = rig-bags, `family` the configuration, `rs_modal_pct` = 100 delta.\n\n"
          + bag_table(rows))
    if plots and mus:
        from rig.controllers.plots import plot_mu

        plot_mu(out / "mu.png", robustness.OMEGA / (2 * np.pi), mus)
        md += "\n![mu](mu.png)\n"
    if check and designs:
        checked = result.check = rig_check(designs, margins, full, surveyed, U_rig, rig_seconds, seed)
        write_csv(out / "rig_check.csv", CHECK_HEADER, checked)
        result.matrix, disagree = confusion(checked)
        loop_agree = sum(1 for r in checked if r[3] == r[4])
        md += ("\n## Prediction against the rig\n\nEach configuration's delta is fitted to its surveyed frequencies "
               "(least squares with the measured U over the design's modes). Predicted: inside the rig rows' stable "
               "interval, with the least damped pole of the nominal family member at that delta. Rig: a closed-loop "
               f"run on that configuration ({sampled_robustness.CHECK_AMPLITUDE_V:g} V rms white noise, the campaign's "
               f"level, {rig_seconds:g} s): `rig_stable` when it completes and its accelerometer RMS over the last "
               f"2 s is under {sampled_robustness.GROWTH_LIMIT:g} times that of seconds 2-4; and the configuration's own "
               "sampled loop (`rig_linear_stable`).\n\n"
               + result.matrix
               + f"\nPrediction and rig run agree in {len(checked) - len(disagree)} of {len(checked)} cells; "
               f"prediction and the configuration's own sampled loop in {loop_agree} of {len(checked)}.\n")
        if disagree:
            md += "\nDisagreements, with the configuration's own sampled loop as the cause's evidence:\n\n" + "".join(
                f"- {r[0]} in configuration {r[1]}: predicted {'stable' if r[3] else 'unstable'}, run {r[7]} (growth {r[8]:.2f}); "
                f"its sampled loop is {'stable' if r[4] else 'unstable'} (spectral radius {r[5]} at {r[6]:.1f} Hz)"
                + (": a stable loop that the interlock stopped" if r[4] and not r[9] else "")
                + (": the deadzone keeps the unstable loop open at this level" if not r[4] and r[9] else "") + "\n"
                for r in disagree)
        loop_only = [r for r in checked if r[3] != r[4]]
        if loop_only:
            md += "\nWhere the prediction and the configuration's sampled loop differ:\n\n" + "".join(
                f"- {r[0]} in configuration {r[1]}: predicted {'stable' if r[3] else 'unstable'}, the sampled loop's "
                f"spectral radius {r[5]} at {r[6]:.1f} Hz (run: {r[7]}, growth {r[8]:.2f})\n" for r in loop_only)
        md += "\n" + markdown(CHECK_HEADER, checked, digits=3)
    atomic_write_text(out / "robustness.md", md)
    return result
