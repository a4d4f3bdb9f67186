"""How good is the bag-set margin's search? (README, the robust flutter margin, ``bag-set``)

    OMP_NUM_THREADS=1 python docs/bag_set_search.py

Per instability (pendulum: every pole; wing: poles above 2 Hz) and structure: the default search's
worst case (``rig.aero.bag_set.search``, seed 0) beside a denser one (64 random points, 4 starts, a
step down to 1/512 of the box) and another seed, and, for the repeated set, brute force on a
6 x 6 x 6 grid; the members built and the wall time of each. Last, the representation at the two
worst members: each one's own p-method flutter beside its matrices on the nominal modes; and the
wing flutter of the wing's worst loading as its span crosses the joint between segments 6 and 7.
"""

import time

import numpy as np

import rig
from rig.aero import bag_set as bs, robust_flutter as rf
from rig.aero.rfa import p_sweep
from rig.campaign.flutter_margin import first_crossings
from rig.model import configurations as cf, params as pm

prm = pm.load()
setup, basis, fit, modes, ranges = bs.nominal_inputs(prm)
speeds = setup.speeds
searches = {"default": {}, "seed 1": {"seed": 1}, "dense": {"n_random": 64, "starts": 4, "min_step": 1 / 512, "max_calls": 400}}
for name, band in (("pendulum", None), ("wing", rf.WING_BAND_HZ)):
    for structure in ("repeated", "independent"):
        s = bs.BagSet(ranges, prm, structure)
        for label, options in searches.items():
            members = bs.Members(basis, modes, fit, setup.density, speeds, prm)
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

# The representation at the worst members (outside the configurations the residual was measured on):
# each member's own p-method flutter (its own modes and Roger fit, as ``ironbird flutter``) beside its
# matrices on the nominal modes.

members = bs.Members(basis, modes, fit, setup.density, speeds, prm)
for name, band, key in (("pendulum", None, "first"), ("wing", rf.WING_BAND_HZ, "wing")):
    r = bs.worst_case(members, bs.BagSet(ranges, prm, "independent"), band)
    b, _, own_fit = setup.aeroelastic(rig.build_article(prm, r.member))
    v, f, mode = first_crossings(p_sweep(b, own_fit, setup.density, speeds))[key]
    print(f"{name:8s} worst member's own p-method {v:7.3f} m/s {f:.3f} Hz ({mode}); on the nominal modes {r.robust_speed:7.3f} m/s "
          f"({100 * (r.robust_speed / v - 1):+.3f} %)", flush=True)

ell = prm["wing"]["semi_span"] / prm["wing"]["segments"]
worst = bs.worst_case(members, bs.BagSet(ranges, prm, "independent"), rf.WING_BAND_HZ).member
bag = worst.sandbags[0]
for span in np.round(6 * ell + np.array([-0.01, -0.005, -0.001, 0.001, 0.005, 0.01]), 4):
    c = cf.Configuration(-1, "scan", tuple(cf.Sandbag(w, float(span), bag.chord_fraction, bag.mass) for w in cf.WINGS))
    print(f"wing flutter, {bag.mass:g} kg at chord {bag.chord_fraction:g} on both wings, span {span:.4f} m "
          f"(joint at {6 * ell:.4f} m): {members.flutter(c, rf.WING_BAND_HZ)[0]:.3f} m/s", flush=True)
for j in [k * ell for k in range(1, int(prm["wing"]["segments"])) if ranges["span"][0] < k * ell < ranges["span"][1]]:
    v = [members.flutter(cf.Configuration(-1, "scan", tuple(cf.Sandbag(w, round(j + d, 4), bag.chord_fraction, bag.mass) for w in cf.WINGS)),
                         rf.WING_BAND_HZ)[0] for d in (-0.001, 0.001)]
    print(f"the same loading 1 mm either side of the joint at {j:.4f} m: {v[0]:.3f} -> {v[1]:.3f} m/s", flush=True)
