"""FS-Hinf-set's wind-tunnel points with other run seeds, and the dry tunnel's parts one at a time.

    OMP_NUM_THREADS=1 python docs/fs_hinf_set_seeds.py SEED CONFIG SPEEDS [truth|emulated] [VARIANT]

SEED: the run seed (the campaign's is 1; a seed draws the sensor noise only); SPEEDS in m/s, e.g.
``2 3 33,36,40,44`` (configuration 3, truth) or ``2 0 38.5,40 emulated true-ideal``. VARIANT (dry
tunnel only; the emulation error breakdown's, ``rig.aero.emulation_error``, here with the law on):
``as-is`` (default: the estimate, the four stinger forces), ``true-state`` (the true modal state
for the estimate), ``ideal`` (the four forces exactly at the stinger sites, no drive),
``true-ideal`` (both), ``true-distributed`` (the true state and the box forces everywhere: no
reduction, the emulation's sampling and delay kept). Prints each point's verdict and growth rate
(README, FS-Hinf-set); the records go to a temporary folder.
"""

import sys
import tempfile
import time
from pathlib import Path

from rig.aero import wind_tunnel

VARIANTS = {"as-is": {}, "true-state": {"state": "true"}, "ideal": {"apply": "ideal"},
            "true-ideal": {"state": "true", "apply": "ideal"}, "true-distributed": {"state": "true", "apply": "distributed"}}

seed, config, speeds = int(sys.argv[1]), int(sys.argv[2]), [float(v) for v in sys.argv[3].split(",")]
mode = sys.argv[4] if len(sys.argv) > 4 else "truth"
variant = sys.argv[5] if len(sys.argv) > 5 else "as-is"
options = VARIANTS[variant]
if options:
    emulated_rig = wind_tunnel.emulated_rig
    wind_tunnel.emulated_rig = lambda *a, **k: emulated_rig(*a, **{**k, **options})
t = time.time()
with tempfile.TemporaryDirectory() as out:
    r = wind_tunnel.run_wind_tunnel(config, speeds, Path(out), controller="FS-Hinf-set", seed=seed, mode=mode)
for x in r.results:
    print(f"{mode} {variant} cfg {config} seed {seed} {x.speed:.2f} m/s: {x.status}, growth {x.growth_rate:+.4f} 1/s "
          f"at {x.frequency_hz:.3f} Hz", flush=True)
print(f"{time.time() - t:.0f} s")
