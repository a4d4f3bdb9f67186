"""How good is the bag-set margin's search? (README, the robust flutter margin, ``bag-set``)

    OMP_NUM_THREADS=1 python docs/bag_set_search.py

Per instability (pendulum: every pole; wing: poles above 2 Hz) and structure: the default search's
worst case (``rig.aero.bag_set.search``, seed 0) beside a denser one (64 random points, 4 starts, a
step down to 1/128 of the box) and another seed, and, for the repeated set, brute force on a
6 x 6 x 6 grid; the members built and the wall time of each.
"""

import time

import numpy as np

import rig
from rig.aero import bag_set as bs, ironbird, robust_flutter as rf
from rig.model import configurations as cf, params as pm

prm = pm.load()
aero = ironbird.aero_parameters(prm.source)
speeds = np.linspace(aero["speed_min"], aero["speed_max"], int(aero["speed_count"]))
setup = ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], speeds)
a0 = rig.build_article(prm, setup.configuration(0))
basis, _, fit = setup.aeroelastic(a0)
ranges = cf.sandbag_ranges(setup.configs)
searches = {"default": {}, "seed 1": {"seed": 1}, "dense": {"n_random": 64, "starts": 4, "min_step": 1 / 128, "max_calls": 400}}
for name, band in (("pendulum", None), ("wing", rf.WING_BAND_HZ)):
    for structure in ("repeated", "independent"):
        s = bs.BagSet(ranges, prm, structure)
        for label, options in searches.items():
            members = bs.Members(basis, rig.normal_modes(a0.model, a0.qpos_eq), fit, setup.density, speeds, prm)
            t = time.time()
            r = bs.worst_case(members, s, band, **options)
            print(f"{name:8s} {structure:11s} {label:8s} {r.robust_speed:7.3f} m/s {r.robust_frequency_hz:.3f} Hz  "
                  f"{bs.describe(r.member)}  ({members.built} members, {time.time() - t:.0f} s)", flush=True)
        if structure == "repeated":
            t = time.time()
            grid = np.array(np.meshgrid(*[np.linspace(0, 1, 6)] * 3, indexing="ij")).reshape(3, -1).T
            v, u = min((members.flutter(s.configuration(u), band)[0], tuple(u)) for u in grid)
            print(f"{name:8s} {structure:11s} grid 6^3 {v:7.3f} m/s  {bs.describe(s.configuration(np.array(u)))}  ({time.time() - t:.0f} s)",
                  flush=True)
