"""A sandbag spread over the wing segments under its footprint, against the twin's box on one segment.

    OMP_NUM_THREADS=1 python docs/sandbag_spread.py spread|segment

The twin attaches each bag rigidly to the one wing segment under its centre
(``rig.model.article.sandbag_pieces``), so a 0.197 m bag rides on one 62.7 mm segment and the
wing flutter jumps where its centre crosses a joint (README, the robust flutter margin). ``spread``
replaces that, for this script only, by one box per segment under the footprint, each carrying the
share of the mass its overlap holds (same total mass, centre and footprint). Prints, per
configuration, the table modes against Table A and the open-loop flutter (own p-method), the wing
flutter of the bag set's worst loading across the joint at 0.3764 m, and the bag-set margin's
searches (the library's defaults). The default (``segment``) prints the same for the twin as it is.
"""
import sys, time
import numpy as np
import rig
from rig.model import article as art, configurations as cf, params as pm, reference
from rig.campaign import runs
from rig.aero import bag_set as bs, ironbird, robust_flutter as rf
from rig.aero.rfa import p_sweep
from rig.campaign.flutter_margin import first_crossings

def spread_pieces(layout, k, bag):
    a = bag.footprint / 2
    lo, hi, ell = bag.span - a, bag.span + a, layout.wing_segment_length
    out = []
    for i in range(layout.wing_segments):
        s0, s1 = max(lo, i * ell), min(hi, (i + 1) * ell)
        if s1 - s0 > 1e-9:
            out.append((f"sandbag_{k}_{len(out) + 1}", (s0 + s1) / 2, (s1 - s0) / 2, (s1 - s0) / (2 * a)))
    return out

if (sys.argv[1:] or ["segment"])[0] == "spread":
    art.sandbag_pieces = spread_pieces
t0 = time.time()
prm = pm.load()
aero = ironbird.aero_parameters(prm.source)
speeds = np.linspace(aero["speed_min"], aero["speed_max"], int(aero["speed_count"]))
setup = ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], speeds)
names = None
for c in range(7):
    a = rig.build_article(prm, setup.configuration(c))
    f = runs.table_frequencies(a)
    names = names or list(f)
    meas = reference.measured_frequencies_hz(c)
    err = [100 * (f[n] / m - 1) for n, m in zip(names, meas)]
    b, _, fit = setup.aeroelastic(a)
    x = first_crossings(p_sweep(b, fit, setup.density, speeds))
    print(f"cfg {c}: table modes vs Table A {' '.join(f'{e:+.2f}' for e in err)} % (worst {max(map(abs, err)):.2f}); "
          f"pendulum {x['first'][0]:.3f} m/s, wing {x['wing'][0]:.3f} m/s {x['wing'][1]:.2f} Hz ({x['wing'][2]})", flush=True)
a0 = rig.build_article(prm, setup.configuration(0))
basis, _, fit0 = setup.aeroelastic(a0)
members = bs.Members(basis, rig.normal_modes(a0.model, a0.qpos_eq), fit0, setup.density, speeds, prm)
for span in (0.3664, 0.3754, 0.3774, 0.40, 0.4568):
    c = cf.Configuration(-1, "scan", tuple(cf.Sandbag(w, span, 0.7696, 2.4858) for w in cf.WINGS))
    print(f"2.4858 kg at chord 0.7696 both wings, span {span}: wing on nominal modes {members.flutter(c, rf.WING_BAND_HZ)[0]:.3f} m/s", flush=True)
ranges = cf.sandbag_ranges(setup.configs)
for name, band in (("pendulum", None), ("wing", rf.WING_BAND_HZ)):
    for structure in ("repeated", "independent"):
        r = bs.worst_case(members, bs.BagSet(ranges, prm, structure), band)
        print(f"{name} {structure}: worst {r.robust_speed:.3f} m/s {r.robust_frequency_hz:.3f} Hz {bs.describe(r.member)}", flush=True)
print(f"{time.time() - t0:.0f} s")
