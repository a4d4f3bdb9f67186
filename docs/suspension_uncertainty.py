"""The suspension modes' U and the pendulum flutter: how well does the thesis's definition describe the bags?

    OMP_NUM_THREADS=1 python docs/suspension_uncertainty.py

The figures of README, the article in air, "The robust flutter margin": the OLS r^2 of each
suspension mode's frequency against tau (the rule's regressor) and against the regressors a
pendulum's physics names (the bags' total mass, sum m y^2); each configuration's own pendulum
flutter beside the family's at delta = tau / tau_max and beside its own model with its suspension
frequencies put back to configuration 0's (what the frequency shift, and what the rest, does).
"""

import numpy as np

from rig.aero import ironbird, robust_flutter as rf
from rig.analysis import mode_uncertainty as mu
from rig.model import params as pm

prm = pm.load()
root = prm["fuselage"]["centre_width"] / 2
s = mu.survey()
names, freqs = mu.suspension_frequencies(s)
cs = sorted(s)


def r2(x, y):
    X = np.column_stack([np.ones_like(x), x])
    c, *_ = np.linalg.lstsq(X, y, rcond=None)
    return 1 - np.sum((y - X @ c) ** 2) / np.sum((y - y.mean()) ** 2)


regressors = {
    "tau = sum m |y| (kg m)": [s[c].moment_kg_m for c in cs],
    "total added mass (kg)": [sum(b.mass for b in s[c].article.config.sandbags) for c in cs],
    "sum m y^2 (kg m^2)": [sum(b.mass * (root + b.span) ** 2 for b in s[c].article.config.sandbags) for c in cs],
}
print("r^2 of each suspension mode's frequency against:", ", ".join(regressors))
for k, n in enumerate(names):
    w = np.array([freqs[c][k] for c in cs])
    print(f"  {n:16s} {freqs[0][k]:.3f} Hz  " + "  ".join(f"{r2(np.array(x), w):.3f}" for x in regressors.values())
          + f"  spread {100 * np.ptp(w) / w[0]:.2f} %")
print(f"correlation of tau with the total added mass: {np.corrcoef(*list(regressors.values())[:2])[0, 1]:.3f}")

aero = ironbird.aero_parameters(prm.source)
speeds = np.linspace(aero["speed_min"], aero["speed_max"], int(aero["speed_count"]))
setup = ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], speeds)
tau_max = max(x.moment_kg_m for x in s.values())
U = mu.flutter_U(mu.flutter_table(s, "twin"))
b0, _, fit0 = setup.aeroelastic(s[0].article)
family = rf.Problem(b0, fit0, setup.density, speeds, U)
for n in names:
    one = rf.Problem(b0, fit0, setup.density, speeds, {n: U[n]})
    print(f"{n} alone at delta -1 / +1: {one.flutter_speed(-1.0)[0]:.2f} / {one.flutter_speed(1.0)[0]:.2f} m/s")
print("config: own pendulum flutter; family at delta = tau / tau_max; own model with configuration 0's suspension frequencies (m/s)")
for c in cs:
    b, _, fit = setup.aeroelastic(s[c].article)
    own = rf.Problem(b, fit, setup.density, speeds, {names[0]: 0.0}).flutter_speed(0.0)[0]
    back = {n: b0.frequencies_hz[b0.names.index(n)] / b.frequencies_hz[b.names.index(n)] - 1 for n in names}
    put_back = rf.Problem(b, fit, setup.density, speeds, back).flutter_speed(1.0)[0]
    d = s[c].moment_kg_m / tau_max
    print(f"  {c}: {own:.2f}; {family.flutter_speed(d)[0]:.2f} at delta {d:.3f}; {put_back:.2f}")
