"""Robustness of the controller suite: 20 % multiplicative, modal-delta sweep, mu, disk margins,
and a check of the predicted delta margins against closed-loop runs on the rig.

    ironbird robustness --model-source {analytic,identified,fe-thesis} --out DIR
                        [--controllers LIST] [--identified DIR] [--rig-check on|off] [--rig-seconds S]

The controllers are designed as ``ironbird design`` does (same model source, nominal configuration).
Writes DIR/robustness.csv (controller,rs_mult_pct,rp_mult_pct,rs_modal_pct,rp_modal_pct, then
evaluated_on (design: the reduced design model; rig: every mode of the linearised article),
mu_margin_pct, delta_minus, delta_plus, disk margins at the plant input and output), DIR/robustness.md,
DIR/mu.png and, with the rig check (default on), DIR/rig_check.csv: per controller and sandbag
configuration the configuration's fitted delta (its surveyed frequencies against the nominal, with
the measured U), whether the modal sweep predicts a stable loop there, the rig's sampled linear
loop for that configuration, and a closed-loop white-noise run on the rig (status, growth of the
accelerometer RMS from the first to the last second).

Margins are percent of a unit delta (or of the 20 % multiplicative level); the modal sweep stops at
500 % or where a mode's stiffness 1 + 2 U delta reaches zero (the family ends there), so the
largest value a margin can take is min(500, 100 / (2 max|U|)).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from tqdm import tqdm

from controllers import suite
from experiments.design import add_model_arguments, controller_list, design_or_report, models_or_report
from rig import lft, robustness
from rig.io import atomic_write_text
from rig.reference import CONFIG_IDS
from rig.tables import markdown, write_csv

HEADER = ("controller", "rs_mult_pct", "rp_mult_pct", "rs_modal_pct", "rp_modal_pct", "evaluated_on", "mu_margin_pct",
          "delta_minus", "delta_plus", "dm_input", "dgm_input_db", "dpm_input_deg", "dm_output", "dgm_output_db", "dpm_output_deg")
CHECK_HEADER = ("controller", "config", "delta_fit", "predicted_stable", "rig_linear_stable", "rig_loop_spectral_radius",
                "rig_loop_worst_hz", "rig_run_status", "rig_run_growth")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="ironbird robustness", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, required=True, help="output folder")
    p.add_argument("--controllers", type=controller_list, default=list(suite.NAMES), help="comma list or 'all' (default all)")
    p.add_argument("--rig-check", choices=("on", "off"), default="on", help="compare the delta margins with the rig's configurations (default on)")
    p.add_argument("--rig-seconds", type=float, default=3.0, help="length of each closed-loop check run (s, default 3)")
    p.add_argument("--seed", type=int, default=0, help="seed of the check runs' noise and disturbance")
    p.add_argument("--plots", choices=("on", "off"), default="on")
    add_model_arguments(p)
    return p


def analyse(design, plant, evaluated_on: str) -> tuple[tuple, robustness.ModalMargins]:
    U = lft.measured_U(design.model.names)
    P = plant.ss()
    rs, rp = robustness.multiplicative(P, design.K)
    mg = robustness.modal_sweep(plant, design.K, U)
    mu = robustness.mu_margin_pct(plant, design.K, U)
    dm = robustness.disk_margins(P, design.K)
    row = (design.name, rs, rp, mg.rs_pct, mg.rp_pct, evaluated_on, mu, -mg.rs_minus, mg.rs_plus,
           dm["dm_input"], dm["dgm_input_db"], dm["dpm_input_deg"], dm["dm_output"], dm["dgm_output_db"], dm["dpm_output_deg"])
    return row, mg


def rig_check(designs, margins, args) -> list[tuple]:
    """Each controller on each sandbag configuration: fitted delta, prediction, linear loop, rig run."""
    from rig import configurations, modal, modal_model, params, signals
    from rig.build import build_article
    from rig.runner import run_experiment

    prm = params.load(args.parameters)
    configs = configurations.load_all(prm, args.configurations)
    rows = []
    nominal = None
    for c in tqdm(CONFIG_IDS, desc="rig check", unit="config"):
        article = build_article(prm, configurations.get(configs, c), source=str(args.configurations))
        modes = modal.normal_modes(article.model, article.qpos_eq)
        full = modal_model.rig_model(article, modes)
        f = modal_model.analytic_model(article, modes)
        nominal = f if c == 0 else nominal
        volts = signals.excitation("white-noise", args.rig_seconds, 1.0, seed=args.seed + c)
        for d in designs:
            names = list(d.model.names)
            U = np.array([lft.measured_U(names)[n] for n in names])
            delta = robustness.fitted_delta(f.select(names).frequencies_hz, nominal.select(names).frequencies_hz, U)
            mg = margins[d.name]
            predicted = -mg.rs_minus < delta < mg.rs_plus
            dc = d.discrete()
            rho, f_worst = robustness.rig_loop_worst(full, dc)
            stable = rho < 1
            run = run_experiment(article, volts, dc, seed=args.seed + c)
            acc = run["accel_in_s2"]
            n1 = int(run.sample_rate_hz)
            growth = float(np.std(acc[-n1:]) / max(np.std(acc[:n1]), 1e-12)) if len(acc) >= 2 * n1 else float("nan")
            rows.append((d.name, c, delta, predicted, stable, f"{rho:.7f}", f_worst, run.status, growth))
    return rows


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if not args.rig_seconds > 2:
        print(f"ironbird robustness: --rig-seconds {args.rig_seconds} must exceed 2 s (growth compares the first and last second)", file=sys.stderr)
        return 2
    models = models_or_report(args, "ironbird robustness")
    if models is None:
        return 2
    model, full, _ = models
    args.out.mkdir(parents=True, exist_ok=True)
    rows, designs, margins, failed = [], [], {}, []
    mus = {}
    for name in tqdm(args.controllers, desc="robustness", unit="controller"):
        d, _ = design_or_report(name, model, "ironbird robustness")
        if d is None:
            failed.append(name)
            continue
        designs.append(d)
        row, mg = analyse(d, d.model, "design")
        margins[name] = mg
        rows.append(row)
        rows.append(analyse(d, full, "rig")[0])
        mus[name] = robustness.mu_repeated_real(d.model, d.K, lft.measured_U(d.model.names))
    write_csv(args.out / "robustness.csv", HEADER, rows)
    md = (f"# Robustness of the controllers designed on the {args.model_source} model\n\n"
          "Percent of a unit modal delta (measured U) or of the 20 % multiplicative level admitted. "
          "`design`: the reduced design model; `rig`: every mode of the linearised article.\n\n"
          + markdown(HEADER[:9], [r[:9] for r in rows], digits=1))
    if args.plots == "on" and mus:
        from controllers.plots import plot_mu

        plot_mu(args.out / "mu.png", robustness.OMEGA / (2 * np.pi), mus)
        md += "\n![mu](mu.png)\n"
    if args.rig_check == "on" and designs:
        check = rig_check(designs, margins, args)
        write_csv(args.out / "rig_check.csv", CHECK_HEADER, check)
        agree = sum(1 for r in check if r[3] == (r[4] and r[7] == "ok" and r[8] < 3))
        md += ("\n## Prediction against the rig\n\nEach configuration's delta is fitted to its surveyed frequencies "
               "(least squares with the measured U over the design's modes). Predicted: inside the modal sweep's "
               "stable interval. Rig: the sampled linear loop of that configuration, and a white-noise run with the "
               f"controller ({args.rig_seconds:g} s; growth = accelerometer RMS last second / first second).\n\n"
               + markdown(CHECK_HEADER, check, digits=3)
               + f"\nPrediction and rig agree in {agree} of {len(check)} cases.\n")
    atomic_write_text(args.out / "robustness.md", md)
    print(markdown(HEADER[:9], [r[:9] for r in rows], digits=1))
    print(f"wrote robustness.csv to {args.out}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
