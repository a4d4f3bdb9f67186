"""The robust flutter margin over a narrower sandbag set, for the decision the README leaves open.

    OMP_NUM_THREADS=1 python docs/bag_hull.py

The ``bag-set`` rule's set (each quantity within the seven configurations' ranges, independently)
holds loadings heavier aft on both wings than any configuration, and its wing-flutter worst case
lies 12.3 % below configuration 3 (README, the robust flutter margin). Which loadings the rig
admits is the issue author's decision; this script gives the figure for one candidate, without
changing the rig's default: the **moment hull**, the loadings whose per-wing bag mass and mass
moments (mass x span station, mass x chord fraction) are a convex combination of the seven
configurations' (a bag-free wing: mass 0), i.e. the mixtures of the thesis's loadings, the bag at
the mixture's centre of mass. A member is represented as ``bag-set`` represents one
(``bag_set.Members``: its own matrices on the nominal modes, exact), its position clipped onto the
wing by ``BagSet.bag`` as the sampler's are; the search is ``bag_set.search`` over u in [0, 1]^6
mapped onto the seven weights by stick-breaking (every vertex of the box is a configuration or a
mixture of the last ones). The worst case found is a member: an upper bound on the hull's.
"""

import time

import numpy as np

from rig.aero import bag_set as bs, robust_flutter as rf
from rig.model import configurations as cf, params as pm

prm = pm.load()
setup, basis, fit, modes, ranges = bs.nominal_inputs(prm)
box = bs.BagSet(ranges, prm, "independent")  # its clipping onto the wing, not its set
ids = sorted(setup.configs)
# Per configuration and wing: (mass, mass x span, mass x chord fraction); a bare wing (0, 0, 0).
moments = np.zeros((len(ids), 2, 3))
for i, c in enumerate(ids):
    for b in setup.configs[c].sandbags:
        moments[i, cf.WINGS.index(b.wing)] = (b.mass, b.mass * b.span, b.mass * b.chord_fraction)


def weights(u: np.ndarray) -> np.ndarray:
    """Stick-breaking: u (6,) in [0, 1] -> seven weights summing to 1."""
    w, left = [], 1.0
    for x in u:
        w.append(left * x)
        left *= 1 - x
    return np.array(w + [left])


def member(u: np.ndarray) -> cf.Configuration:
    mix = np.tensordot(weights(np.clip(u, 0, 1)), moments, axes=1)  # (2 wings, 3)
    bags = []
    for wing, (m, ms, mc) in zip(cf.WINGS, mix):
        if m <= 0:
            continue
        (m0, m1), (s0, s1), (c0, c1) = (ranges[q] for q in bs.QUANTITIES)
        b = box.bag(wing, [(m - m0) / (m1 - m0), (ms / m - s0) / (s1 - s0), (mc / m - c0) / (c1 - c0)])
        if b is not None:
            bags.append(b)
    config = cf.Configuration(-1, "moment-hull member", tuple(bags), cf.describe_sandbags(tuple(bags)))
    cf.validate(config, prm, "moment-hull member")
    return config


members = bs.Members(basis, modes, fit, setup.density, setup.speeds, prm)
for name, band in (("wing", rf.WING_BAND_HZ), ("pendulum", None)):
    t = time.time()
    own = {c: members.flutter(setup.configs[c], band)[0] for c in ids}
    lowest = min(own, key=own.get)
    u, v, _ = bs.search(lambda x: members.flutter(member(x), band)[0], 6, lambda x: bs.key(member(x)))
    f = members.flutter(member(u), band)[1]
    print(f"{name:8s} configurations on the nominal modes: " + ", ".join(f"{c}: {own[c]:.2f}" for c in ids) + " m/s", flush=True)
    print(f"{name:8s} moment-hull worst case {v:.3f} m/s, {f:.3f} Hz: {bs.describe(member(u))}; weights "
          f"{np.round(weights(np.clip(u, 0, 1)), 3).tolist()} (configurations {ids}); {100 * (1 - v / own[lowest]):+.2f} % below "
          f"configuration {lowest}'s {own[lowest]:.2f} m/s ({members.built} members built, {time.time() - t:.0f} s)", flush=True)
