"""One experiment on the virtual rig: tare, then an excitation through the 500 Hz DAQ loop.

    ironbird run --config N --excitation {chirp,sym-sine-burst,asym-sine-burst,white-noise,step,sine-dwell}
                 [--input 1|2|both] [--controller NAME_OR_FILE] --duration S --seed K --out DIR
                 [--rerun save|spawn|off] [--amplitude V] [--f0 HZ] [--f1 HZ] [--frequency HZ]
                 [--step-time S] [--delay-ms MS] [--actuator-calibration JSON] [--hardware-seed K]
                 [--name NAME] [--timestep S]

Writes DIR/<run>.h5 (every channel with unit and sample rate, metadata, status; see rig/h5.py)
and, unless ``--rerun off``, DIR/<run>.rrd (``spawn`` also streams it to a viewer). The run
name is cfg<N>_<excitation>_in<input>_<controller>_seed<K>.

Excitation volts go to the disturbance pair (input 1 = gust_left, 2 = gust_right). Controllers:
``none`` (open loop, default), ``demo-velocity-feedback`` (a test loop, not a design), or an .npz
file with A, B, C, D (4 inputs: accelerometers in in/s^2; 2 outputs: aileron_left, aileron_right)
and dt = 0.002 s, optionally ``output_unit`` ("N", default: forces through the actuator lookup;
or "V") and ``name``. The exit status is 0 for a completed run, 1 when the interlock aborted it
(its data are still written), 2 for input refused before the run.
"""

from __future__ import annotations

import argparse
import re
import sys
import time
from pathlib import Path

from rig.model import configurations, params
from rig.hardware import daq
from rig.experiment import signals
from rig.paths import DEFAULT_CONFIGURATIONS, DEFAULT_PARAMETERS


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="ironbird run", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", type=int, default=0, help="configuration 0-6 (default 0, nominal)")
    p.add_argument("--excitation", required=True, help=f"test signal: {', '.join(signals.EXCITATIONS)}")
    p.add_argument("--input", default="both", help="disturbance inputs driven: 1 (gust_left), 2 (gust_right) or both (default)")
    p.add_argument("--controller", default="none", help="none (default), demo-velocity-feedback, or an .npz file (A, B, C, D, dt)")
    p.add_argument("--duration", type=float, required=True, help="experiment length (s), after the 0.5 s tare")
    p.add_argument("--seed", type=int, required=True, help="seed of every random draw in the run (noise, drift, white noise)")
    p.add_argument("--out", type=Path, required=True, help="output folder")
    p.add_argument("--rerun", choices=("save", "spawn", "off"), default="save", help="Rerun recording: save .rrd (default), spawn a viewer (and save), off")
    p.add_argument("--viewer-port", type=int, default=9876, help="port of the Rerun viewer for --rerun spawn (default 9876; one is started unless it is listening)")
    p.add_argument("--amplitude", type=float, default=1.0, help="signal amplitude (V, default 1.0)")
    p.add_argument("--f0", type=float, default=1.0, help="chirp start frequency (Hz, default 1)")
    p.add_argument("--f1", type=float, default=40.0, help="chirp end frequency (Hz, default 40)")
    p.add_argument("--frequency", type=float, default=5.3, help="sine-dwell frequency (Hz, default 5.3, 1st bending)")
    p.add_argument("--step-time", type=float, default=0.1, help="step instant (s, default 0.1)")
    p.add_argument("--delay-ms", type=float, default=daq.COMPUTE_DELAY_S * 1e3,
                   help=f"computational delay from input sampling to output update (ms; between two physics steps, the step it falls in takes the mean force; "
                        f"default {daq.COMPUTE_DELAY_S * 1e3:g}, the real-time target's execution time, see rig.hardware.daq)")
    p.add_argument("--actuator-calibration", type=Path, default=None,
                   help="actuator_lookup.json from ironbird calibrate-actuators (default: the units' nominal curves)")
    p.add_argument("--hardware-seed", type=int, default=0, help="which actuator units the rig has (default 0)")
    p.add_argument("--name", default=None, help="run name (default from the settings)")
    p.add_argument("--timestep", type=float, default=None, help="override the physics step (s; diagnostics, default the parameter file's)")
    p.add_argument("--parameters", type=Path, default=DEFAULT_PARAMETERS)
    p.add_argument("--configurations", type=Path, default=DEFAULT_CONFIGURATIONS)
    return p


EXCITATION_OPTIONS = {"chirp": {"f0_hz": "f0", "f1_hz": "f1"}, "sine-dwell": {"frequency_hz": "frequency"}, "step": {"start_s": "step_time"}}


def run_name(args: argparse.Namespace, controller_name: str) -> str:
    if args.name:
        return args.name
    ctrl = re.sub(r"[^A-Za-z0-9_.-]+", "-", controller_name)
    return f"cfg{args.config}_{args.excitation}_in{args.input}_{ctrl}_seed{args.seed}"


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    from rig import experiment

    # Everything refusable is refused before the (second-long) model build.
    try:
        options = {k: getattr(args, a) for k, a in EXCITATION_OPTIONS.get(args.excitation, {}).items()}
        volts = signals.excitation(args.excitation, args.duration, args.amplitude, input=args.input, seed=args.seed, **options)
        daq.check_drive(volts, f"excitation {args.excitation!r} at {args.amplitude:g} V")
        controller = experiment.load_controller(args.controller)
        if controller is not None:
            experiment.check_controller(controller)
        prm = params.load(args.parameters)
        if args.timestep is not None:
            prm = prm.replace({("simulation", "timestep"): args.timestep})
        config = configurations.get(configurations.load_all(prm, args.configurations), args.config)
        calibration = None
        if args.actuator_calibration is not None:
            from rig.hardware.actuators import ActuatorCalibration

            calibration = ActuatorCalibration.load(args.actuator_calibration)
    except (ValueError, OSError, params.ParameterError, configurations.ConfigurationError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2

    from rig.model.build import build_article
    from rig.experiment.h5 import write_run

    article = build_article(prm, config, source=str(args.configurations))
    try:
        rig = experiment.Rig(article, hardware_seed=args.hardware_seed, delay_s=args.delay_ms * 1e-3, actuator_calibration=calibration)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    name = run_name(args, getattr(controller, "name", "none") if controller is not None else "none")
    meta = {"excitation": args.excitation, "input": args.input, "amplitude_v": args.amplitude, "duration_s": args.duration,
            "excitation_options": options, "run_name": name, "command": "ironbird run " + " ".join(argv if argv is not None else sys.argv[1:]),
            "actuator_calibration": str(args.actuator_calibration or "nominal")}
    outputs = []
    t0 = time.perf_counter()
    if args.rerun == "spawn":  # streamed while it runs (and saved)
        from rig.report.live import LiveRecording

        unit = getattr(controller, "output_unit", "N") if controller is not None else "N"
        with LiveRecording(article, args.out / f"{name}.rrd", spawn=True, port=args.viewer_port, name=f"ironbird_{name}",
                           control_unit=unit) as live:
            result = rig.run(volts, controller, args.duration, seed=args.seed, metadata=meta, observer=live)
            wall = time.perf_counter() - t0
            live.finish(result)
        outputs.append(args.out / f"{name}.rrd")
    else:
        result = rig.run(volts, controller, args.duration, seed=args.seed, metadata=meta)
        wall = time.perf_counter() - t0
    outputs.insert(0, write_run(args.out / f"{name}.h5", result, {"wall_time_s": wall}))
    if args.rerun == "save":
        from rig.report.live import record_run

        outputs.append(record_run(article, result, args.out / f"{name}.rrd", name=f"ironbird_{name}"))
    speed = f", {(result.n + rig.n_tare) / rig.rate_hz / wall:.2f}x real time" if result.ok else ""
    print(f"{name}: {result.status}; {result.n} samples at {result.sample_rate_hz:g} Hz{speed}; "
          f"wrote {', '.join(str(p) for p in outputs)}")
    return 0 if result.ok else 1


if __name__ == "__main__":
    sys.exit(main())
