"""Benchmark: the campaign on one worker against several, side by side, and Monte Carlo throughput.

    ironbird bench-campaign [--configs 0,1,2] [--controllers LQGF,InvSens] [--duration S] [--workers 1,N,...]
                            [--samples N] [--repeat R] [--co-run on|off] [--simulate 4,8,16] [--simulate-from DIR]
                            [--parameters FILE]

Runs the same campaign (the configurations given, all three signals, open loop and the
controllers) into fresh temporary folders with each ``--workers`` count (1: in this process;
more: a local Dask cluster; one number N means 1,N; default 1 and this machine's cores), then a
Monte Carlo of ``--samples`` draws on the largest count, and prints wall times, runs per minute
and the speed-up over one worker. The campaigns must give identical tables; the benchmark says so
or fails. The wall times include controller design and, for a cluster, starting its workers; the
runs' own time is shown apart. ``--simulate``: what clusters of those sizes would take, simulated
from the one-worker run's measured costs (``rig.campaign.scaling``; not a measurement);
``--simulate-from DIR`` simulates them from a campaign folder's stored runs instead, running nothing
but the designs (timed). ``--co-run on`` ends with the machine's own ceiling
(``rig.campaign.scaling.co_run``): bare physics stepping in one process alone and in as many
processes as the largest count at once, so the speed-up can be read against what the cores give.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

from rig.campaign import executor, runs
from rig.campaign.driver import CampaignSpec, LoopRequest, run_campaign
from rig.campaign.montecarlo import MonteCarloSpec, run_montecarlo
from rig.campaign.scaling import co_run, folder_costs, simulate
from rig.experiments.common import config_list, loop_list, positive_int
from rig.report.campaign import norm_rows


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="ironbird bench-campaign", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--configs", type=config_list, default=[0, 1, 2], help="configurations (default 0,1,2)")
    p.add_argument("--controllers", type=loop_list, default=["LQGF", "InvSens"], help="controllers besides the open loop (default LQGF,InvSens)")
    p.add_argument("--duration", type=float, default=12.0, help="run length (s, default 12, the campaign's)")
    p.add_argument("--workers", type=worker_counts, default=worker_counts(str(executor.default_workers())),
                   help="worker counts to run, e.g. 1,2 (default 1 and the cores; one number N means 1,N)")
    p.add_argument("--samples", type=int, default=4, help="Monte Carlo draws (default 4; 0 skips it)")
    p.add_argument("--repeat", type=positive_int, default=1,
                   help="rounds of the whole sequence (1 worker, the cluster, the Monte Carlo), interleaved so that a drift of the "
                        "machine's speed reaches both sides of a ratio alike; the medians are printed (default 1)")
    p.add_argument("--simulate", type=worker_counts, default=[], help="cluster sizes to simulate from the measured costs, e.g. 4,8,16")
    p.add_argument("--parameters", type=Path, default=None,
                   help="parameter file (default the model's, mass-scaled at a 0.5 ms step; e.g. one with [simulation] "
                        "mass_scaling = 0 and timestep = 0.00025, the unscaled comparison candidate)")
    p.add_argument("--co-run", choices=("on", "off"), default="off",
                   help="also measure the machine's parallel efficiency: bare stepping alone and in N processes at once (default off; about 40 s)")
    p.add_argument("--simulate-from", type=Path, default=None,
                   help="simulate --simulate's sizes from a campaign folder's stored runs (its designs timed again here) instead of running")
    return p


def worker_counts(text: str) -> list[int]:
    """'N' (1 and N) or 'A,B,...' -> sorted distinct worker counts, 1 first."""
    counts = sorted({positive_int(t) for t in text.split(",")})
    return counts if len(counts) > 1 or counts == [1] else [1] + counts


def _timed(fn, spec):
    """(wall s, result) of fn(spec), its progress bars silenced; the result's counts get the
    client's CPU time (s, this process, all its threads, a local cluster's scheduler included)."""
    t, cpu = time.perf_counter(), executor.process_cpu_s()
    with contextlib.redirect_stderr(io.StringIO()):
        result = fn(spec)
    result.counts["client_cpu_s"] = executor.process_cpu_s() - cpu
    return time.perf_counter() - t, result


def _design(loops) -> float:
    return loops.model_s + sum(loops.design_s.values())


def _cpu(counts: dict) -> str:
    w = counts.get("workers_cpu_s")
    return f"{counts['client_cpu_s']:.1f} | {'-' if w is None else f'{w:.1f}'}"


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.simulate_from is not None:
        try:
            run_s, design, names, model_s = folder_costs(args.simulate_from)
        except ValueError as exc:
            print(f"ironbird bench-campaign: {exc}", file=sys.stderr)
            return 2
        one = simulate(run_s, design, 1, model_s=model_s).wall_s
        print(f"SIMULATED, not measured (rig.campaign.scaling): {len(run_s)} stored runs of {args.simulate_from} "
              f"({sum(c for _, c in run_s):.1f} s, longest {max(c for _, c in run_s):.1f} s), designs timed here "
              f"(design model {model_s:.1f} s, {', '.join(f'{n} {d:.1f} s' for n, d in zip(names[1:], design))}), cluster start 1.5 s, "
              "50 ms to store a run:")
        _simulated_table([(w, simulate(run_s, design, w, startup_s=1.5, store_s=0.05, model_s=model_s)) for w in args.simulate or [1, 2]], one,
                         "simulated 1 worker")
        return 0
    if args.parameters is not None and not args.parameters.is_file():
        print(f"ironbird bench-campaign: --parameters {args.parameters}: no such file", file=sys.stderr)
        return 2
    loops = LoopRequest(args.controllers, parameters=args.parameters)
    load0 = os.getloadavg()[0]
    counts = args.workers if 1 in args.workers else [1] + args.workers  # the speed-up's reference
    rounds = []  # per round: ({workers: (wall s, result)}, Monte Carlo (wall s, result) or None)
    with tempfile.TemporaryDirectory(prefix="ironbird-bench-") as tmp:
        for r in range(args.repeat):
            if r:
                executor.stop_forkserver()  # every round's cluster starts cold, as a user's command does
            out = Path(tmp) / f"round{r}"
            results = {}
            for w in counts:
                spec = CampaignSpec(out=out / f"w{w}", configs=args.configs, signals=list(runs.SIGNALS), loops=loops,
                                    duration_s=args.duration, workers=w)
                results[w] = _timed(run_campaign, spec)
            mc = None
            if args.samples > 0:
                mc = _timed(run_montecarlo, MonteCarloSpec(out=out / "mc", samples=args.samples, loops=loops,
                                                           duration_s=args.duration, workers=counts[-1]))
            rounds.append((results, mc))
    reference = norm_rows(rounds[0][0][1][1].summaries)
    same = all(norm_rows(r.summaries) == reference for results, _ in rounds for _, r in results.values())
    n = len(rounds[0][0][1][1].summaries)
    print(f"ironbird bench-campaign: {n} runs of {args.duration:g} s (+0.5 s tare); configurations "
          f"{','.join(map(str, args.configs))}, 3 signals, OL + {','.join(args.controllers)}")
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, Python {platform.python_version()}, "
          f"load average {load0:.1f} at the start, {os.getloadavg()[0]:.1f} at the end")
    print()
    print("| executor | wall (s) | design (s) | runs alone (s) | runs/min | speed-up | CPU client (s) | CPU workers (s) |")
    print("|---|---|---|---|---|---|---|---|")
    for r, (results, mc) in enumerate(rounds):
        tag = f" round {r + 1}" if args.repeat > 1 else ""
        wall1 = results[1][0]
        for w, (wall, result) in results.items():
            where = " (in process)" if w == 1 else " (local Dask cluster)"
            print(f"| {w} worker{'s' if w > 1 else ''}{where}{tag} | {wall:.1f} | {_design(result.loops):.1f} | "
                  f"{result.counts['wall_s']:.1f} | {n / wall * 60:.1f} | {wall1 / wall:.2f}x | {_cpu(result.counts)} |")
        if mc is not None:
            wall, result = mc
            print(f"| Monte Carlo, {args.samples} draws (+ nominal), {counts[-1]} workers{tag} | {wall:.1f} | "
                  f"{_design(result.loops):.1f} | {result.counts['wall_s']:.1f} | {len(result.summaries) / wall * 60:.1f} | - | {_cpu(result.counts)} |")
    if args.co_run == "on":
        w, steps, tries = counts[-1], 60_000, 3
        alone, together = co_run(w, steps, tries)
        eff = alone / (sum(together) / len(together))
        print(f"| the machine: bare stepping, {steps} steps, best of {tries}, 1 process alone / {w} at once (CPU s) | {alone:.2f} / "
              f"{' '.join(f'{t:.2f}' for t in together)} | - | - | - | **{w * eff:.2f}x** at most "
              f"({eff * 100:.0f} % per process) | - | - |")
    if args.repeat > 1:
        for w in counts[1:]:
            ups = [results[1][0] / results[w][0] for results, _ in rounds]
            print(f"\n{w} workers over 1, {args.repeat} rounds: median {statistics.median(ups):.2f}x (from {min(ups):.2f}x to {max(ups):.2f}x)")
        if args.samples > 0:
            rate = [len(mc[1].summaries) / mc[0] * 60 for _, mc in rounds]
            print(f"Monte Carlo runs/min, {args.repeat} rounds: median {statistics.median(rate):.1f} (from {min(rate):.1f} to {max(rate):.1f})")
    results = rounds[0][0]
    print(f"\ntables from {', '.join(map(str, counts))} workers{' in every round' if args.repeat > 1 else ''} identical: {same}")
    print("(wall times include controller design and, for the cluster, starting its worker processes; CPU: user + system "
          "time of this process and of the cluster's workers, which the machine's load does not move much"
          + ("; the machine's row: the speed-up no scheduling can beat here, workers x a process's speed when they all "
             "step at once)" if args.co_run == "on" else ")"))
    if args.simulate:
        _print_simulated(results, args.simulate)
    return 0 if same else 1


def _print_simulated(results, sizes) -> None:
    """The one-worker run's per-run and design costs scheduled on larger clusters (simulated)."""
    wall1, r1 = results[1]
    names = r1.loops.names
    run_s = [(names.index(s["spec"]["loop"]), s["wall_s"]) for s in r1.summaries]
    design = [r1.loops.design_s.get(n, 0.0) for n in names[1:]]
    model_s = r1.loops.model_s
    start = max((r.counts["start_s"] for w, (_, r) in results.items() if w > 1), default=0.0)
    store = r1.counts["store_s"] / max(1, r1.counts["ran"])
    print(f"\nSIMULATED, not measured (rig.campaign.scaling): the 1-worker run's costs ({sum(c for _, c in run_s):.1f} s of runs, "
          f"{model_s + sum(design):.1f} s of design, {store * 1000:.0f} ms to store a run) on W workers, cluster start {start:.1f} s:")
    _simulated_table([(w, simulate(run_s, design, w, startup_s=start, store_s=store, model_s=model_s)) for w in sizes], wall1, "1 worker measured")


def _simulated_table(rows, reference_s: float, reference: str) -> None:
    print(f"| workers | wall (s) | speed-up over {reference} | limited by |")
    print("|---|---|---|---|")
    for w, sim in rows:
        print(f"| {w} | {sim.wall_s:.1f} | {reference_s / sim.wall_s:.2f}x | {sim.bound} |")

if __name__ == "__main__":
    sys.exit(main())
