"""The closed-loop robust flutter margin of one suppression law, stage by stage (the README's table).

    OMP_NUM_THREADS=1 python docs/closed_loop_margin.py LAW OUT [DRAWS]

LAW one of rig.aero.closed_loop_margin.LAWS. The same library calls as ``ironbird montecarlo
--wind-tunnel --controllers LAW`` (rig.campaign.flutter_margin_closed_loop.ClosedLoop) without the
open loop's margins and draws, which that command also computes: the seven configurations, the
repeated set's worst case, DRAWS draws (default 20, draw seed 0, stable at 30 m/s) and the
independent set's worst case, the tables rewritten under OUT after each stage (so a stopped run
leaves the stages done).
"""

import sys
import time
from pathlib import Path

import rig
from rig.aero import bag_set, ironbird
from rig.analysis import mode_uncertainty
from rig.campaign import flutter_margin_closed_loop as fc
from rig.campaign.flutter_margin import _blank_nan
from rig.model import params as pm
from rig.model.configurations import random_configurations, sandbag_ranges
from rig.tables import write_csv


def main(law: str, out: Path, draws: int = 20) -> None:
    t0, c0 = time.time(), time.process_time()
    prm = pm.load()
    aero = ironbird.aero_parameters(prm.source)
    setup = ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], [10.0, 20.0])
    surveyed = mode_uncertainty.survey(None, None)
    a0 = rig.build_article(prm, setup.configuration(0))
    b0, _, f0 = setup.aeroelastic(a0)
    members = bag_set.Members(b0, surveyed[0].modes, f0, setup.density, setup.speeds, prm)
    cl = fc.ClosedLoop.start([law], a0, b0, f0, members, setup.density, 30.0, setup.configs)
    ranges = sandbag_ranges(setup.configs)

    def save(stage):
        robust, summary = fc.rows(cl, {})
        for name, header, rows in (("robust_flutter_closed_loop.csv", fc.ROBUST_HEADER, robust),
                                   ("flutter_configurations_closed_loop.csv", fc.CONFIG_HEADER, cl.config_rows),
                                   ("montecarlo_flutter_closed_loop.csv", fc.DRAW_HEADER, cl.draw_rows),
                                   ("montecarlo_flutter_closed_loop_summary.csv", fc.SUMMARY_HEADER, summary)):
            write_csv(out / name, header, _blank_nan(rows))
        print(f"{law}: {stage} done, {time.time() - t0:.0f} s wall, {time.process_time() - c0:.0f} s CPU, "
              f"{cl.schedules[law].designs} designs, {members.built} members built", flush=True)

    for cid in range(7):
        config = setup.configuration(cid)
        a = rig.build_article(prm, config)
        b, _, f = setup.aeroelastic(a)
        cl.configuration(cid, config, a, b, f)
        print(cl.config_rows[-1], flush=True)
    save("configurations")
    cl.search({"repeated": bag_set.BagSet(ranges, prm, "repeated")})
    save("repeated set")
    for i, cfg in enumerate(random_configurations(setup.configs, prm, draws, 0)):
        a = rig.build_article(prm, cfg)
        b, _, f = setup.aeroelastic(a)
        cl.draw(i, a, b, f)
    save(f"{draws} draws")
    cl.search({"independent": bag_set.BagSet(ranges, prm, "independent")})
    save("independent set")


if __name__ == "__main__":
    main(sys.argv[1], Path(sys.argv[2]), int(sys.argv[3]) if len(sys.argv) > 3 else 20)
