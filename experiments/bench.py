"""Benchmark: bare physics stepping against the rig's open- and closed-loop experiments.

    ironbird bench [--config N] [--duration S] [--seed K] [--repeat R] [--timestep S] [--unscaled]

On one model (the article with the rig's stiction applied), measures
- bare ``mj_step`` throughput: one call of nstep = all the steps, and a Python loop of
  ``mj_step(nstep=substeps)`` per 500 Hz sample (the loop's floor), both at rest; and the
  same loop with the coil forces of the chirp below written into ``ctrl`` (the physics alone
  costs more when driven: the armatures' stiction makes the constraint solver iterate), and that
  with the sensors evaluated only on each sample's last substep, as the per-sample loop steps;
- the open-loop experiment (a chirp on both gust inputs; drive chain precomputed, physics by
  ``mujoco.rollout``), and the same through the per-sample loop;
- the closed-loop experiment (the same chirp, a random stable 10-state controller with 4 inputs
  and 2 outputs in the loop).
- the wind tunnel (``--wind-tunnel SPEED``, default 25 m/s, 0 to leave it out): the same chirp
  through the per-sample loop with ``rig.aero.tunnel``'s aerodynamics as the physics hook, the
  load recomputed before every physics step, once per sample held from its start, and once per
  sample evaluated at its midpoint (``rig.aero.tunnel.HOLDS``; ``ironbird wind-tunnel`` runs the
  parameter file's ``[aero] load_hold``); the aero's own cost is its wall time beyond the open
  loop's per-sample loop, as a fraction of the bare step (goal <= 30 %); and the dry wind tunnel at the same speed
  (``--mode emulated`` as the hardware runs it: ``rig.aero.emulation.Emulator`` as the rig's
  controller, the Kalman filter on the four accelerometers, Roger's aerodynamics, the four stinger
  forces through the calibration lookup), the same chirp on the gusts (goal <= 1.5x).
Each as physics steps per second, real-time factor (simulated s per CPU s, tare included) and
cost ratio to bare stepping (time per physics step / bare's), in CPU time (``time.process_time``,
best of ``--repeat`` rounds, each round running every row once in turn: every row runs on one
thread, CPU time is the least disturbed by other load on a shared machine, and the interleaving
lets a drift of the machine's speed reach both sides of a ratio alike). Goal: closed loop <= 1.5x.

The default article carries selective mass scaling (``rig.model.mass_scaling``) at the parameter
file's 0.5 ms step. ``--unscaled``: the same rows on the comparison candidate, the article built
without it at a 0.25 ms step (or ``--timestep``), the loop's computational delay the hardware's
0.25 ms as always; no air rows. (``--mass-scaling`` is gone: it is now the default.)

``--step-candidates``: instead, the candidates for a cheaper physics step side by side
(``rig.analysis.step_benchmark``): CPU time per step, real-time factor and ratio to the committed
setting, and the fidelity of each (the six table modes as stepped, the transition's spectral radius,
a driven chirp's accelerometers with stiction against the committed setting's); then
``mujoco.rollout`` with several runs per call on one and on several threads.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys

import mujoco


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="ironbird bench", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", type=int, default=0, help="configuration 0-6 (default 0)")
    p.add_argument("--duration", type=float, default=10.0, help="experiment length (s, default 10)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--repeat", type=int, default=3, help="best of this many rounds, every row once per round (default 3)")
    p.add_argument("--timestep", type=float, default=None, help="override the physics step (s; default the parameter file's)")
    p.add_argument("--wind-tunnel", type=float, default=25.0, help="air speed of the wind-tunnel rows (m/s, default 25; 0: no such rows)")
    p.add_argument("--unscaled", action="store_true",
                   help="build without selective mass scaling (the default has it) at a 0.25 ms step (or --timestep); no air rows")
    p.add_argument("--mass-scaling", action="store_true", help=argparse.SUPPRESS)  # now the default: refused below
    p.add_argument("--step-candidates", action="store_true", help="measure the physics-step candidates instead (speed and fidelity)")
    return p


def step_candidates(args) -> int:
    from rig.analysis import step_benchmark
    from rig.model import params
    from rig.model.build import article_from_files

    prm = params.load()
    rows = step_benchmark.step_candidates(prm, args.config, repeat=max(1, args.repeat))
    print(f"ironbird bench --step-candidates: configuration {args.config}, CPU time (process_time), best of {args.repeat}")
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, Python {platform.python_version()}, mujoco {mujoco.__version__}\n")
    print("| candidate | us/step | spread | real-time factor | ratio | damper wraps | spectral radius | freq change % | damping error % | other modes' damping change % | response diff | status |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r.name} | {r.us_per_step:.2f} | {100 * r.spread:.1f} % | {r.real_time_factor:.2f} | {r.ratio:.3f} | {r.wraps} | "
              f"{r.spectral_radius:.6f} | {r.frequency_change_pct:.4f} | {r.damping_error_pct:.3f} | {r.other_damping_change_pct:.2f} | {r.response_difference:.1e} | {r.status} |")
    print("\n| mujoco.rollout (wall time) | s per run | max state difference |\n|---|---|---|")
    for name, wall, diff in step_benchmark.rollout_threads(article_from_files(args.config), repeat=max(1, args.repeat)):
        print(f"| {name} | {wall:.3f} | {diff:.1e} |")
    return 0


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.mass_scaling:
        print("error: --mass-scaling: selective mass scaling at a 0.5 ms step is now the model's default "
              "([simulation] mass_scaling = 1 in the parameter file); run without it, or with --unscaled for "
              "the 0.25 ms comparison candidate", file=sys.stderr)
        return 2
    if args.step_candidates:
        return step_candidates(args)
    if not (args.wind_tunnel >= 0 and args.wind_tunnel < 340):
        print(f"error: --wind-tunnel {args.wind_tunnel}: a speed 0 <= V < 340 m/s", file=sys.stderr)
        return 2
    if not args.duration > 0:
        print(f"error: --duration {args.duration}: must be positive", file=sys.stderr)
        return 2
    import numpy as np

    from rig.model import configurations, params
    from rig import experiment
    from rig.experiment import signals
    from rig.analysis import step_benchmark
    from rig.model.build import build_article

    prm = params.load()
    if args.unscaled:
        prm = prm.replace({("simulation", "mass_scaling"): 0, ("simulation", "timestep"): args.timestep or 0.00025})
        args.wind_tunnel = 0.0
    elif args.timestep is not None:
        prm = prm.replace({("simulation", "timestep"): args.timestep})
    try:
        config = configurations.get(configurations.load_all(prm), args.config)
    except configurations.ConfigurationError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    article = build_article(prm, config)
    rig = experiment.Rig(article)
    m = rig.model
    samples = rig.n_tare + int(round(args.duration * rig.rate_hz))
    steps = samples * rig.substeps
    h = m.opt.timestep
    volts = signals.excitation("chirp", args.duration, 1.0, input="both")
    cases = step_benchmark.loop_cases(rig, volts, args.duration, args.seed)
    if args.wind_tunnel > 0:
        from rig.aero.bench_rows import air_rows

        cases += air_rows(prm, article, rig, args.wind_tunnel, volts, args.duration, args.seed)
    rows, rounds = step_benchmark.timed_rows(cases, args.repeat, steps)

    bare = rows[0][1] / steps
    sim_s = steps * h
    print(f"ironbird bench: configuration {config.id}, {args.duration:g} s + {rig.n_tare / rig.rate_hz:g} s tare, "
          f"{steps} physics steps of {h * 1e3:g} ms ({rig.substeps} per 500 Hz sample), nv = {m.nv}")
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, Python {platform.python_version()}, mujoco {mujoco.__version__}")
    print(f"CPU time (process_time), best of {args.repeat} rounds, the rows interleaved in each")
    print()
    w = max(len(name) for name, _, _ in rows)
    print(f"| {'run':<{w}} | {'CPU (s)':>8} | {'steps/s':>9} | {'real-time factor':>16} | {'ratio to bare':>13} | status")
    print(f"|{'-' * (w + 2)}|{'-' * 10}|{'-' * 11}|{'-' * 18}|{'-' * 15}|-------")
    for name, wall, status in rows:
        print(f"| {name:<{w}} | {wall:8.3f} | {steps / wall:9.0f} | {sim_s / wall:16.2f} | {wall / steps / bare:13.2f} | {status}")
    names = [r[0] for r in rows]
    closed_row = rows[names.index("closed loop (10-state controller)")]
    closed = closed_row[1] / steps / bare

    def paired(name: str) -> str:
        r = sorted(step_benchmark.paired_ratios(rounds, name, rows[0][0]))
        return f"; each round's own ratio {r[0]:.2f}-{r[-1]:.2f}x, median {float(np.median(r)):.2f}x"

    print(f"\nclosed loop costs {closed:.2f}x bare stepping (best of each row{paired(closed_row[0])}; goal <= 1.5x, issue 18's <= 1.1x)")
    for name, wall, _ in rows:
        if name.startswith("emulated"):
            print(f"{name} costs {wall / steps / bare:.2f}x bare stepping (best of each row{paired(name)}; goal <= 1.5x; issue 18's <= 1.2x)")
    loop_wall = rows[names.index("open loop (per-sample loop)")][1]
    for name, wall, _ in rows:
        if name.startswith("wind tunnel"):
            print(f"{name}: the aero load costs {100 * (wall - loop_wall) / rows[0][1]:.0f} % of the bare physics step "
                  f"(beyond the open loop's per-sample loop; goal <= 30 %)")
    # The loop's Python work per sample does not depend on the physics step; its share does.
    extra = (closed_row[1] - rows[3][1]) / samples * 1e6
    print(f"closed-loop work per sample beyond its own stepping (driven, sensors on the last substep): {extra:.0f} us"
          f" (bare at rest: {rows[0][1] / steps * 1e6:.0f} us per physics step, {rig.substeps} steps per sample)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
