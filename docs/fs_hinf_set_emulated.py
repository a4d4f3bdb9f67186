"""FS-Hinf-set in the dry tunnel at configuration 0: which of the emulation's parts loses it.

    OMP_NUM_THREADS=1 python docs/fs_hinf_set_emulated.py VARIANT SEED

VARIANT: ``as-is`` (the hardware path: the estimate, the four stinger forces), ``true-state`` (the
true modal state in place of the estimate), ``ideal`` (the four forces exactly at the stinger
sites, no drive), ``true-ideal`` (both), ``true-distributed`` (the true state and the box forces
everywhere: no reduction, the emulation's sampling and delay kept): the emulation error breakdown's
variants (``rig.aero.emulation_error``), each with the law on, at 38.5 and 40 m/s; SEED the run
seed (the campaign's is 1). Prints each point's verdict (README, FS-Hinf-set); folders under /tmp.
"""
import sys, time
from pathlib import Path
from rig.aero import wind_tunnel
variant = sys.argv[1]; seed = int(sys.argv[2])
orig = wind_tunnel.emulated_rig
opts = {"true-state": {"state": "true"}, "ideal": {"apply": "ideal"}, "true-ideal": {"state": "true", "apply": "ideal"}, "as-is": {}, "true-distributed": {"state": "true", "apply": "distributed"}}[variant]
def patched(*a, **k):
    k.update(opts); return orig(*a, **k)
wind_tunnel.emulated_rig = patched
t = time.time()
r = wind_tunnel.run_wind_tunnel(0, [38.5, 40.0], Path(f"/tmp/s14/hvar_{variant}_{seed}"), controller="FS-Hinf-set", seed=seed, mode="emulated")
for x in r.results:
    print(f"{variant} seed {seed} {x.speed:.2f}: {x.status} {x.growth_rate:+.4f} 1/s {x.frequency_hz:.3f} Hz", flush=True)
print(f"{time.time()-t:.0f} s")
