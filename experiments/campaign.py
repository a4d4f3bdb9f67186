"""The dry-wind-tunnel campaign: every configuration x test signal x loop on the rig, band H-infinity norms.

    ironbird campaign [--out DIR] [--configs all|N,M,...] [--controllers all|NAME,...|FILE.npz,...]
                      [--signals all|sym-sine-burst,asym-sine-burst,white-noise] [--workers N | --scheduler ADDRESS]
                      [--quick] [--model-source fe-thesis|analytic|identified] [--identified DIR]
                      [--duration S] [--seed K] [--rerun off|save] [--plots on|off]

For every sandbag configuration, test signal and loop (open loop ``OL`` and each controller,
designed on the ``--model-source`` model of the nominal configuration, default ``fe-thesis`` as
the thesis did; or .npz files from ``ironbird design``), one closed-loop disturbance test on the
rig (tare, then ``--duration`` s of the signal on the gust pair), the disturbance-to-accelerometer
response estimated and smoothed (``rig.analysis.disturbance_gain``) and its H-infinity norm in dB over
2-6, 2-16 and 2-35 Hz. Writes

    DIR/hinf_norms.csv          config,controller,signal,band,norm_db,status (dB re 1 (in/s^2)/V)
    DIR/hinf_tables.md          per signal: rows configurations, column groups bands, columns loops
    DIR/report.md               settings, tables, figures, aborted runs, timing
    DIR/range_<signal>.png      range over configurations of each loop's sigma_max vs the open loop's
    DIR/change_<signal>.png     % change of the dB gain vs open loop over frequency and configuration
    DIR/controllers/<name>.npz  the loops as run
    DIR/runs/<key>.h5, .json    every run's data and summary (.rrd with --rerun save)
    DIR/campaign.json           the campaign's specification

Runs are independent tasks on ``--workers`` processes (default: this machine's cores; 1 runs
them in this process) or on a Dask cluster (``--scheduler tcp://host:port``). Results do not
depend on the executor: each run's seed comes from its specification. A rerun with the same
arguments reuses the completed runs (kill it any time); a folder of another specification is
refused. ``--quick``: the nominal configuration only, 8 s runs (the README's first command).
Exit status: 0 when every run completed (``ok`` or ``aborted`` by the interlock), 1 when a run
failed or a design could not be made, 2 for input refused before any work.

    ironbird campaign --wind-tunnel [--out DIR] [--configs all|N,M,...] [--modes all|truth,emulated]
                      [--controllers all|none,FS-LQG,...|FILE.npz] [--decay S] [--seed K] [--max-runs N]
                      [--workers N | --scheduler ADDRESS] [--parameters FILE] [--configurations FILE]

The flutter campaign instead (``rig.campaign.flutter_campaign``): per configuration, tunnel mode
and loop (the open loop ``none`` and every suppression law, ``rig.aero.suppression.NAMES``), the
flutter speed from wind-tunnel runs at speeds bracketing the growth rate's zero around the model's
prediction (at most --max-runs speeds, default 4; with a law on, a speed read growing is run at
the next two seeds and voted), as content-addressed, resumable runs on the same
executor. Writes DIR/flutter_campaign.csv (config,mode,controller,flutter_speed_m_s,
flutter_frequency_hz,method), DIR/wind_tunnel.csv (every run), DIR/flutter_campaign.md (the
tables: configurations x loops per mode, gains in % over the open loop, emulated against truth),
DIR/runs/<key>.h5, .json. Exit status as above.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from rig.campaign import runs
from rig.campaign.driver import CampaignSpec, LoopRequest, Refused, failed_runs
from rig.experiments.common import add_loop_arguments, config_list, signal_list
from rig.report.campaign import improvement_table, run_and_report

DEFAULT_OUT = Path("results/campaign")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="ironbird campaign", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, help=f"results folder (default {DEFAULT_OUT})")
    p.add_argument("--configs", type=config_list, default=None, help="'all' (default) or a comma list of 0-6")
    p.add_argument("--signals", type=signal_list, default=list(runs.SIGNALS), help="'all' (default) or a comma list")
    p.add_argument("--quick", action="store_true", help="nominal configuration only, 8 s runs")
    p.add_argument("--duration", type=float, default=None, help=f"test length after the tare (s; default {runs.DURATION_S:g}, --quick {runs.QUICK_DURATION_S:g})")
    p.add_argument("--rerun", choices=("off", "save"), default="off", help="save a Rerun recording of every run (default off)")
    p.add_argument("--plots", choices=("on", "off"), default="on")
    add_loop_arguments(p)
    return p


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if "--wind-tunnel" in argv:
        return wind_tunnel([a for a in argv if a != "--wind-tunnel"])
    args = build_parser().parse_args(argv)
    prog = "ironbird campaign"
    configs = args.configs if args.configs is not None else ([0] if args.quick else config_list("all"))
    duration = args.duration if args.duration is not None else (runs.QUICK_DURATION_S if args.quick else runs.DURATION_S)
    spec = CampaignSpec(out=args.out, configs=configs, signals=args.signals, duration_s=duration, seed=args.seed,
                        hardware_seed=args.hardware_seed, workers=args.workers, scheduler=args.scheduler,
                        loops=LoopRequest(args.controllers, args.model_source, args.identified, args.parameters, args.configurations))
    try:
        result = run_and_report(spec, plots=args.plots == "on", rerun=args.rerun == "save")
    except (Refused, runs.SpecMismatch, ValueError) as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"\n{prog}: interrupted; completed runs are kept, rerun the same command to finish", file=sys.stderr)
        return 130
    for f in result.loops.failed:
        print(f"{prog}: design failed, left out: {f}", file=sys.stderr)
    names, summaries, counts = result.loops.names, result.summaries, result.counts
    if len(names) > 1:
        print("Mean change of the band norms against the open loop (dB; negative = less disturbance gain):\n")
        print(improvement_table(summaries, names, configs, args.signals))
    aborted = sum(1 for s in summaries if s["status"].startswith("aborted"))
    bad = failed_runs(summaries)
    print(f"{prog}: {len(summaries)} runs ({counts['ran']} ran in {counts['wall_s']:.1f} s, {counts['reused']} reused), "
          f"{aborted} aborted by the interlock, {len(bad)} failed; wrote hinf_norms.csv, hinf_tables.md, report.md to {args.out}")
    for s in bad:
        print(f"{prog}: run {s['key']} failed: {s['status']}", file=sys.stderr)
    return 1 if (bad or result.loops.failed) else 0


def wind_tunnel(argv: list[str]) -> int:
    from rig.aero.wind_tunnel import DECAY_S, MODES
    from rig.campaign import flutter_campaign as fc
    from rig.report.flutter_campaign import run_and_report

    prog = "ironbird campaign --wind-tunnel"

    def typed(f):
        def parse(text):
            try:
                return f(text)
            except ValueError as exc:
                raise argparse.ArgumentTypeError(str(exc)) from None
        return parse

    p = argparse.ArgumentParser(prog=prog, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=Path("results/flutter_campaign"), help="results folder (default results/flutter_campaign)")
    p.add_argument("--configs", type=config_list, default=config_list("all"), help="'all' (default) or a comma list of 0-6")
    p.add_argument("--modes", type=typed(fc.mode_list), default=None, help="'all' (default) or a comma list of truth, emulated")
    p.add_argument("--controllers", type=typed(fc.controller_list), default=None,
                   help="'all' (default: none and every suppression law) or a comma list of none, suppression names, .npz files")
    p.add_argument("--decay", type=float, default=DECAY_S, help=f"free decay per run (s, default {DECAY_S:g})")
    p.add_argument("--seed", type=int, default=1, help="seed of the runs' noise (default 1, as ironbird wind-tunnel)")
    p.add_argument("--max-runs", type=int, default=fc.MAX_RUNS, help=f"speeds per series at most (default {fc.MAX_RUNS}; a law-on vote's runs not counted)")
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: the machine's cores; 1: in this process)")
    p.add_argument("--scheduler", default=None, help="Dask scheduler address (tcp://host:port) instead of local workers")
    p.add_argument("--parameters", type=Path, default=None)
    p.add_argument("--configurations", type=Path, default=None)
    args = p.parse_args(argv)
    spec = fc.FlutterCampaignSpec(out=args.out, configs=args.configs, modes=args.modes or list(MODES), controllers=args.controllers,
                                  decay_s=args.decay, seed=args.seed, max_runs=args.max_runs, workers=args.workers,
                                  scheduler=args.scheduler, parameters=args.parameters, configurations=args.configurations)
    try:
        result, table = run_and_report(spec, progress=lambda text: print(text, flush=True))
    except (fc.FlutterCampaignError, Refused, runs.SpecMismatch) as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"\n{prog}: interrupted; completed runs are kept, rerun the same command to finish", file=sys.stderr)
        return 130
    c = result.counts
    print(table)
    print(f"{prog}: {len(result.rows)} series, {c['ran']} runs ran, {c['reused']} reused, {c['failed']} failed, "
          f"{c['wall_s']:.1f} s wall, {c['cpu_s']:.0f} CPU s in the runs; wrote {', '.join(f.name for f in result.files)} to {args.out}")
    return 1 if c["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
