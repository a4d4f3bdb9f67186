"""FS-Hinf-set's wind-tunnel points with other run seeds (the campaign's is 1; a seed draws the sensor noise only).

    OMP_NUM_THREADS=1 python docs/fs_hinf_set_seeds.py SEED CONFIG SPEEDS [truth|emulated]

e.g. ``2 3 33,36,40,44`` (configuration 3, truth) or ``2 0 38.5,40,42 emulated``; prints each
point's verdict and growth rate (README, the FS-Hinf-set gap diagnosed); folders under /tmp.
"""
import sys, time
from pathlib import Path
from rig.aero import wind_tunnel
seed, cfg = int(sys.argv[1]), int(sys.argv[2]); mode = sys.argv[4] if len(sys.argv) > 4 else "truth"
speeds = [float(v) for v in sys.argv[3].split(",")]
t = time.time()
r = wind_tunnel.run_wind_tunnel(cfg, speeds, Path(f"/tmp/s14/hset_{mode}_c{cfg}_s{seed}"), controller="FS-Hinf-set", seed=seed, mode=mode)
for x in r.results:
    print(f"{mode} cfg {cfg} seed {seed} {x.speed:.2f} m/s: {x.status} growth {x.growth_rate:+.4f} 1/s at {x.frequency_hz:.3f} Hz", flush=True)
print(f"{time.time() - t:.0f} s")
