"""The ``ironbird`` command: one subcommand per script in experiments/."""

from __future__ import annotations

import importlib
import os
import sys

# One BLAS thread per process unless the user says otherwise, set before numpy loads: the rig's
# matrices are small (a 96 x 96 eigenvalue solve at most), and two BLAS threads against another
# process on a 2-core machine made such a solve 35x slower (README, Speed). Dask and process
# workers inherit it. Results do not depend on it.
BLAS_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")

COMMANDS = {
    "modal-survey": ("rig.experiments.modal_survey", "modal survey per configuration vs the measured frequencies"),
    "calibrate-model": ("rig.experiments.calibrate_model", "fit structure and sandbag placements to Table A"),
    "build-model": ("rig.experiments.build_model", "write the article as MJCF (article.xml, scene.xml, meshes)"),
    "calibrate-actuators": ("rig.experiments.calibrate_actuators", "virtual test stand: voltage-to-force calibration of the four stingers"),
    "run": ("rig.experiments.run", "one experiment on the rig (500 Hz DAQ loop), recorded to HDF5 and Rerun"),
    "bench": ("rig.experiments.bench", "benchmark: bare stepping vs open- and closed-loop experiments"),
    "identify": ("rig.experiments.identify", "modal identification from chirp tests on the rig, scored against the survey"),
    "design": ("rig.experiments.design", "the thesis's controller suite on a modal model, discretised at 500 Hz for the rig"),
    "fidelity": ("rig.experiments.fidelity", "closed-loop fidelity: why each loop goes unstable on the rig, one suspected cause removed at a time"),
    "robustness": ("rig.experiments.robustness", "robustness of the controllers: multiplicative, modal-delta sweep, mu, disk margins"),
    "campaign": ("rig.experiments.campaign", "the closed-loop disturbance campaign: configurations x signals x loops, band H-inf norms"),
    "bench-campaign": ("rig.experiments.bench_campaign", "benchmark: the campaign on 1 worker vs several, Monte Carlo throughput"),
    "montecarlo": ("rig.experiments.montecarlo", "random sandbag configurations: distribution of band norms per controller"),
    "flutter": ("rig.experiments.flutter", "the article in air: doublet-lattice aerodynamics, p-k and RFA p-method flutter per configuration"),
    "wind-tunnel": ("rig.experiments.wind_tunnel", "flutter test on the rig in the virtual wind tunnel: aero loads in the physics, decay fits, flutter predictions"),
}


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0] in ("-h", "--help") or argv[0] not in COMMANDS:
        lines = [f"  {name:<18}{help_}" for name, (_, help_) in COMMANDS.items()]
        print("usage: ironbird COMMAND [options]\n\nThe virtual Iron Bird rig.\n\ncommands:\n" + "\n".join(lines))
        if argv and argv[0] not in ("-h", "--help"):
            print(f"\nerror: unknown command {argv[0]!r}", file=sys.stderr)
            return 2
        return 0
    for var in BLAS_THREAD_VARS:
        os.environ.setdefault(var, "1")
    module = importlib.import_module(COMMANDS[argv[0]][0])
    return module.main(argv[1:])


if __name__ == "__main__":
    sys.exit(main())
