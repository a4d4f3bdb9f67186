"""Monte Carlo over sandbag configurations: how often does each controller beat the open loop?

    ironbird montecarlo --samples N [--out DIR] [--signal white-noise|sym-sine-burst|asym-sine-burst]
                        [--controllers all|NAME,...|FILE.npz,...] [--draw-seed K] [--duration S]
                        [--workers N | --scheduler ADDRESS] [--model-source ...] [--seed K]

Draws N sandbag configurations uniformly within the ranges of the seven real ones (one bag per
wing; span, chord position and mass each between the smallest and largest of the real bags,
mass from 0; ``rig.model.configurations.random_configurations``, seeded by ``--draw-seed``), runs the
open loop and each controller on each with one test signal (the campaign's run, so the same
store, keys and resumption), and writes

    DIR/montecarlo.csv          draw,controller,band,norm_db,improves_on_ol,fitted_delta,inside_predicted_margin,status
    DIR/montecarlo_summary.csv  per controller and band: completed runs, mean/std/p5/p50/p95 of the norm (dB),
                                fraction of draws improving on the open loop, the predicted delta interval and
                                the fraction of draws inside it, fraction that stayed stable (not aborted)
    DIR/draws.csv               the drawn configurations (mass in kg, span in m, chord fraction) and their
                                table-mode frequencies (Hz)
    DIR/montecarlo.md, DIR/montecarlo_<band>.png  report, norm distributions

The predicted margins are the robustness analysis's modal-delta sweep (``rig.analysis.robustness``) on
each controller's design model with the thesis's measured U; each draw's delta is fitted to its
surveyed table-mode frequencies against the nominal configuration's (least squares).

    ironbird montecarlo --wind-tunnel --samples N --speed V [--out DIR] [--draw-seed K] [--flutter-uncertainty bag-set|bags|thesis|twin]
                        [--controllers all|FS-Hinf,FS-Hinf-set,FS-Hinf-nominal,FS-LQG-nominal]

The article in air instead (``rig.campaign.flutter_margin``): the p-method flutter of each draw, of
the seven configurations, and the robust flutter margin over the modal delta (configuration 0,
the uncertainty of ``[uncertainty] flutter_margin_U`` or --flutter-uncertainty: "bag-set", the set
of loadings the draws come from (one bag per wing, each member's own matrices on the nominal modes,
its worst case searched: an upper bound); "bags", the two wings' bags' matrices on the nominal flutter modes fitted by the thesis's rule (delta in [0, 1]
per wing); "twin", the measured U and the twin's fit on the suspension modes; or "thesis", the
measured U only; repeated scalar and independent deltas), for the first instability and the wings' flutter (poles above 2 Hz); writes
DIR/flutter_uncertainty.csv (the U used), DIR/montecarlo_flutter.csv (per draw),
DIR/montecarlo_flutter_summary.csv (fraction of draws stable at V m/s, flutter-speed percentiles,
the margins), DIR/robust_flutter.csv (the margins against the configurations) and
DIR/flutter_configurations.csv. With --controllers (suppression laws designed on one model,
``rig.aero.closed_loop_margin.LAWS``; 'all' for every one; ``bag-set`` only) the closed-loop
margin too (``rig.campaign.flutter_margin_closed_loop``): each law redesigned at every speed of a
1 m/s grid, the crossing bisected with the law designed there, the set's worst member searched as
the open loop's; DIR/robust_flutter_closed_loop.csv, DIR/flutter_configurations_closed_loop.csv,
DIR/montecarlo_flutter_closed_loop.csv (per draw and law, stable at V m/s with the law designed
there) and DIR/montecarlo_flutter_closed_loop_summary.csv. The other loop arguments (--signal,
--workers, ...) do not apply to it.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from rig.campaign import runs
from rig.campaign.driver import LoopRequest, Refused, failed_runs
from rig.campaign.montecarlo import MonteCarloSpec
from rig.experiments.common import add_loop_arguments, loop_list, positive_int
from rig.report.montecarlo import run_and_report

DEFAULT_OUT = Path("results/montecarlo")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="ironbird montecarlo", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--samples", type=positive_int, required=True, help="number of random sandbag configurations")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, help=f"results folder (default {DEFAULT_OUT})")
    p.add_argument("--signal", choices=runs.SIGNALS, default="white-noise", help="test signal (default white-noise)")
    p.add_argument("--draw-seed", type=int, default=0, help="seed of the configuration draws (default 0)")
    p.add_argument("--duration", type=float, default=runs.DURATION_S, help=f"test length after the tare (s, default {runs.DURATION_S:g})")
    p.add_argument("--plots", choices=("on", "off"), default="on")
    p.add_argument("--wind-tunnel", action="store_true", help="flutter of the draws in air and the robust flutter margin")
    p.add_argument("--speed", type=float, default=None, help="with --wind-tunnel: air speed at which stability is counted (m/s)")
    p.add_argument("--flutter-uncertainty", choices=("bag-set", "bags", "thesis", "twin"), default=None,
                   help="with --wind-tunnel: the margin's uncertainty (default the parameter file's [uncertainty] flutter_margin_U)")
    add_loop_arguments(p, controllers=str)  # parsed in main: suite loops, or with --wind-tunnel suppression laws
    return p


def controllers(p: argparse.ArgumentParser, args) -> list[str] | None:
    """--controllers as the mode reads it: the suite's loops, or with --wind-tunnel the closed-loop margin's laws."""
    from rig.aero.closed_loop_margin import LAWS, check_controllers

    if args.controllers is None:
        return None
    try:
        if not args.wind_tunnel:
            return loop_list(args.controllers)
        names = [] if args.controllers == "none" else list(LAWS) if args.controllers == "all" else [
            t.strip() for t in args.controllers.split(",") if t.strip()]
        return list(check_controllers(names))
    except (argparse.ArgumentTypeError, ValueError) as exc:
        p.error(f"--controllers {args.controllers!r}: {exc}")


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    args.controllers = controllers(parser, args)
    prog = "ironbird montecarlo"
    if args.wind_tunnel or args.speed is not None or args.flutter_uncertainty:
        return wind_tunnel(args, prog)
    spec = MonteCarloSpec(out=args.out, samples=args.samples, signal=args.signal, draw_seed=args.draw_seed,
                          duration_s=args.duration, seed=args.seed, hardware_seed=args.hardware_seed, workers=args.workers,
                          scheduler=args.scheduler,
                          loops=LoopRequest(args.controllers, args.model_source, args.identified, args.parameters, args.configurations))
    try:
        result, table = run_and_report(spec, plots=args.plots == "on")
    except (Refused, runs.SpecMismatch, ValueError) as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"\n{prog}: interrupted; completed runs are kept, rerun the same command to finish", file=sys.stderr)
        return 130
    print(table)
    judged = result.fraction_predicted_correctly()
    if judged:
        print(f"{prog}: the robustness analysis predicted the closed-loop stability (the run completing) of "
              f"{judged[0]:.1%} of {judged[1]} draw x controller pairs")
    counts = result.counts
    rate = counts["ran"] / counts["wall_s"] * 60 if counts["ran"] else float("nan")
    print(f"{prog}: {len(result.summaries)} runs ({counts['ran']} ran at {rate:.1f} runs/min, {counts['reused']} reused); "
          f"wrote montecarlo.csv to {args.out}")
    bad = failed_runs(result.summaries)
    for s in bad:
        print(f"{prog}: run {s['key']} failed: {s['status']}", file=sys.stderr)
    return 1 if (bad or result.loops.failed) else 0


def wind_tunnel(args, prog: str) -> int:
    from rig.campaign.flutter_margin import FlutterMonteCarloSpec, run_flutter_montecarlo
    from rig.tables import markdown

    if not args.wind_tunnel or args.speed is None:
        print(f"{prog}: --speed goes with --wind-tunnel (so does --flutter-uncertainty), and --wind-tunnel needs --speed (m/s)", file=sys.stderr)
        return 2
    spec = FlutterMonteCarloSpec(out=args.out, samples=args.samples, speed=args.speed, draw_seed=args.draw_seed,
                                 parameters=args.parameters, configurations=args.configurations, uncertainty=args.flutter_uncertainty,
                                 controllers=tuple(args.controllers or ()))
    try:
        result = run_flutter_montecarlo(spec, progress=lambda text: print(text, flush=True))
    except ValueError as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    from rig.campaign.flutter_margin import ROBUST_HEADER, SUMMARY_HEADER

    print(markdown(SUMMARY_HEADER, result.summary))
    print(markdown(ROBUST_HEADER, result.robust_rows))
    if result.closed_rows is not None:
        from rig.campaign.flutter_margin_closed_loop import ROBUST_HEADER as CLOSED, SUMMARY_HEADER as CLOSED_SUMMARY

        print(markdown(CLOSED_SUMMARY, result.closed_summary))
        print(markdown(CLOSED, result.closed_rows))
    print(f"{prog}: wrote {', '.join(f.name for f in result.files)} to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
