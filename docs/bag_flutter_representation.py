"""The bag matrices' family of the robust flutter margin: how well does it represent the configurations?

    OMP_NUM_THREADS=1 python docs/bag_flutter_representation.py

The figures of README, the article in air, "The robust flutter margin" (the `bags` rule): per
configuration its own p-method flutter (pendulum: every pole; wing: poles above 2 Hz) beside (a) its
own M, C, K on configuration 0's flutter modes with configuration 0's aerodynamics (the
representation), (b) the bags' mass held at the nominal equilibrium (rig.analysis.bag_family's dM
and the weight's dK, the configuration's own damping: no load stiffening) and (c) the fitted
family at delta = tau / tau_max; the fore-aft pendulum's frequency in (a), (b) and the
configuration's own; the r^2 of each mode's generalised mass against tau.
"""

import numpy as np

from rig.aero import bag_flutter as bfl, ironbird, robust_flutter as rf
from rig.aero.structure import ModalBasis
from rig.analysis import bag_family as bf, mode_uncertainty as mu
from rig.model import params as pm

prm = pm.load()
s = mu.survey()
aero = ironbird.aero_parameters(prm.source)
speeds = np.linspace(aero["speed_min"], aero["speed_max"], int(aero["speed_count"]))
setup = ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], speeds)
b0, _, fit0 = setup.aeroelastic(s[0].article)
family = bfl.bag_family(s, b0, prm)
tau_max = max(x.moment_kg_m for x in s.values())
q0, P = s[0].article.qpos_eq, b0.shapes
x = b0.names.index("suspension_x")


def flutter(basis, fit, band):
    return rf.Problem(basis, fit, setup.density, speeds, {basis.names[0]: 0.0}, band_hz=band).flutter_speed(0.0)[0]


def fore_aft_hz(basis):
    w2, v = np.linalg.eig(np.linalg.solve(basis.M, basis.K))
    return float(np.sqrt(w2[np.argmax(np.abs(v[x]))].real) / (2 * np.pi))


print("config: own; own matrices on the nominal modes; bags' mass held; family at tau / tau_max (m/s) | fore-aft Hz own, on nominal, held")
for c in sorted(s):
    b, _, fit = setup.aeroelastic(s[c].article)
    exact = bfl.on_nominal_modes(b0, s[c].modes, s[0].modes)
    held = exact if c == 0 else ModalBasis(P, b0.frequencies_hz, b0.names, b0.M + P.T @ bf.bag_mass_matrix(s[c].article, q0) @ P,
                                           exact.C, b0.K + P.T @ bf.bag_weight_stiffness(s[c].article, q0) @ P)
    member = family.member(s[c].moment_kg_m / tau_max)
    for name, band in (("pendulum", None), ("wing", rf.WING_BAND_HZ)):
        own = flutter(b, fit, band)
        on, hd, fam = (flutter(y, fit0, band) for y in (exact, held, member))
        print(f"  {c} {name:8s} {own:7.3f}; {on:7.3f} ({100 * (on / own - 1):+.3f} %); {hd:7.3f} ({100 * (hd / own - 1):+.2f} %); "
              f"{fam:7.3f} ({100 * (fam / own - 1):+.2f} %)")
    print(f"    fore-aft pendulum {b.frequencies_hz[b.names.index('suspension_x')]:.4f} / {fore_aft_hz(exact):.4f} / {fore_aft_hz(held):.4f} Hz")
print("mode: frequency factor - 1 at delta = 1 (diagonal reading), r^2 of its generalised mass against tau")
for r in bfl.table_rows(family):
    print(f"  {r[0]:16s} {r[2]:+.4f}  r^2 {r[5]:.2f}")
