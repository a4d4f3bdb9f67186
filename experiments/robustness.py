"""Robustness of the controller suite: 20 % multiplicative, modal-delta sweep, mu, disk margins,
and the analysis's prediction of each configuration checked against the rig.

    ironbird robustness --model-source {analytic,identified,fe-thesis} --out DIR
                        [--controllers LIST] [--identified DIR] [--rig-check on|off] [--rig-seconds S]

The controllers are designed as ``ironbird design`` does (same model source, nominal configuration).
Writes DIR/robustness.csv: per controller two rows, ``evaluated_on`` = design (the reduced design
model in continuous time, the thesis's analysis) and rig (every mode of the linearised nominal
article in the rig's sampled loop: held input, 0.25 ms delay, amplifier, ADXL203 filter;
``rig.analysis.sampled_robustness``), with columns controller,rs_mult_pct,rp_mult_pct,rs_modal_pct,
rp_modal_pct,evaluated_on,mu_margin_pct,delta_minus,delta_plus, disk margins at the plant input and
output (dB, deg), and for the modal margins where each fails: rs_modal_limit / rp_modal_limit
(``instability``, ``performance`` or ``sweep limit``: the family ends there, a bound rather than a
found margin), rs_modal_hz / rp_modal_hz and rs_modal_mode / rp_modal_mode, family ("modal delta").
And per controller six rows ``evaluated_on`` = rig-bags, family = "cfg<c> bags": configuration c's
sandbags on the nominal article at delta times their mass, the modes re-solved
(``rig.analysis.bag_family``), swept in the same sampled loop from 0 to family_delta_max;
rs_modal_pct = 100 delta of the first instability (rs_modal_limit, rs_modal_hz, rs_modal_mode) or of the
sweep's end (``sweep limit``); the nominal plant's margins left empty. DIR/modal_uncertainty.csv:
the rig family's U per mode (mode,nominal_hz,U,U_source,U_twin_fit,twin_fit_r2: the measured U on the
table modes, the twin's own fit on the out-of-table modes below the sensor band). DIR/robustness.md
(with the confusion matrix of prediction against rig), DIR/mu.png and, with the rig check (default
on), DIR/rig_check.csv: per controller and configuration the fitted delta, the prediction
(predicted_stable, predicted_least_damped_hz, predicted_least_damping from the nominal family
member at that delta), the configuration's own sampled loop (rig_linear_stable, spectral radius,
frequency, least damped pole) and a closed-loop run at the campaign's white-noise level
(rig_run_status, rig_run_growth, and rig_stable: completed and not growing).

Margins are percent of a unit delta (or of the 20 % multiplicative level).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from rig.controllers import suite
from rig.controllers.assessment import assess_suite
from rig.controllers.sources import ModelError, design_models
from rig.experiments.common import add_model_arguments, controller_list


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="ironbird robustness", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, required=True, help="output folder")
    p.add_argument("--controllers", type=controller_list, default=list(suite.NAMES), help="comma list or 'all' (default all)")
    p.add_argument("--rig-check", choices=("on", "off"), default="on", help="compare the delta margins with the rig's configurations (default on)")
    p.add_argument("--rig-seconds", type=float, default=8.0, help="length of each closed-loop check run (s, default 8; growth compares seconds 2-4 with the last 2)")
    p.add_argument("--seed", type=int, default=0, help="seed of the check runs' noise and disturbance")
    p.add_argument("--plots", choices=("on", "off"), default="on")
    add_model_arguments(p)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    prog = "ironbird robustness"
    if not args.rig_seconds >= 6:
        print(f"{prog}: --rig-seconds {args.rig_seconds} must be at least 6 s (three 2 s windows)", file=sys.stderr)
        return 2
    try:
        model, full, _ = design_models(args.model_source, args.identified, args.parameters, args.configurations)
    except ModelError as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    result = assess_suite(model, full, args.controllers, args.out, source=args.model_source, check=args.rig_check == "on",
                          rig_seconds=args.rig_seconds, seed=args.seed, parameters=args.parameters,
                          configurations_file=args.configurations, plots=args.plots == "on")
    for cause in result.failed.values():
        print(f"{prog}: {cause}", file=sys.stderr)
    if result.matrix:
        print(result.matrix)
    print(result.table())
    print(result.bags())
    print(f"wrote robustness.csv to {args.out}")
    return 1 if result.failed else 0


if __name__ == "__main__":
    sys.exit(main())
