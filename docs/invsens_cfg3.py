"""InvSens in configuration 3: do the sandbags destabilise its loop through the frequencies or the shapes?

    python docs/invsens_cfg3.py

The figures of docs/closed_loop_fidelity.md, "What is left, and why"."""

from dataclasses import replace

import numpy as np
from rig.analysis import mode_uncertainty as mu, modal_model as mm, robustness as rb
from rig.controllers import suite
from rig.controllers.sources import design_models

s = mu.survey(configs=(0, 3))
dc = suite.design("InvSens", design_models("fe-thesis")[0]).discrete()
full0, full3 = (mm.rig_model(s[c].article, s[c].modes) for c in (0, 3))


def radius(p):
    """(|z|, Hz) of the sampled loop's largest pole between 20 and 45 Hz."""
    z = np.linalg.eigvals(rb.rig_loop_A(p, dc))
    f = np.abs(np.angle(z)) / (2 * np.pi * dc.dt)
    i = np.argmax(np.abs(z) * ((f > 20) & (f < 45)))
    return round(float(abs(z[i])), 6), round(float(f[i]), 1)


def with_frequencies(p, f):
    """p's shapes and damping ratios at the frequencies f (Hz)."""
    C = p.damping_matrix.copy()
    C[np.diag_indices(len(f))] *= f / p.frequencies_hz
    return replace(p, frequencies_hz=f, damping_matrix=C)


mac = mu.mass_mac(s[0].modes.shapes, s[3].modes.shapes, s[0].modes.M)
f3_of_0 = s[3].modes.frequencies_hz[mac.argmax(1)]  # configuration 3's frequency of each nominal mode
f0_of_3 = s[0].modes.frequencies_hz[mac.argmax(0)]
print("nominal", radius(full0), "configuration 3", radius(full3))
print("nominal shapes, configuration 3 frequencies", radius(with_frequencies(full0, f3_of_0)))
print("configuration 3 shapes, nominal frequencies", radius(with_frequencies(full3, f0_of_3)))
i = full0.names.index("mode_12")
for x in (0.97, 0.96, 0.95, 0.94):
    f = np.array(full0.frequencies_hz, dtype=float); f[i] *= x
    print(f"nominal, mode_12 (second torsion, symmetric) x {x}", radius(with_frequencies(full0, f)))

# The family rule of thumb (each out-of-table mode below 50 Hz takes the U of its family's table
# mode), against the twin's own U: where the sweep of the rig family ends for InvSens.
from rig.analysis import lft, sampled_robustness as sr  # noqa: E402
from rig.model.reference import MODE_NAMES  # noqa: E402

twin = mu.rig_U(mu.survey(), mu.max_hz())
m = lft.measured_U(MODE_NAMES)
family = m | {"mode_12": m["torsion_1_sym"], "mode_13": m["torsion_1_asym"], "mode_14": m["bending_2_sym"],
              "mode_15": m["bending_2_asym"], "mode_16": m["torsion_1_sym"]}
for name, U in (("twin U", twin), ("family U", family)):
    print(name, {n: round(u, 4) for n, u in U.items() if n not in MODE_NAMES}, sr.sampled_sweep(full0, dc, U, performance=False).rs_plus)

# The sandbag family (rig.analysis.bag_family): configuration 3's bags on the nominal article at
# delta times their mass, the modes re-solved (shapes and frequencies move together).
from rig.analysis import bag_family as bf  # noqa: E402

fam = bf.families(s)[3]
for delta in (0.0, 0.25, 0.5, 0.52, 0.53, 0.75, 1.0):
    print(f"configuration 3's bags x {delta}", radius(fam.member(delta)))
import scipy.linalg  # noqa: E402

_, Phi = scipy.linalg.eigh(fam.K0 + fam.dK, fam.M0 + fam.dM)  # the member's shapes at delta = 1
print("configuration 3's bags x 1 with the nominal article's damping (modal dampers not re-tuned)",
      radius(replace(fam.member(1.0), damping_matrix=Phi.T @ s[0].modes.C @ Phi)))
print("sweep", bf.stability_sweep(fam, dc))
