"""The closed-loop robust flutter margin of the scheduled suppression laws (rig.aero.closed_loop_margin):
the scan-and-bisect crossing, design limits ending the search, the set's worst member, the verdicts."""

import math

import numpy as np
import pytest

from rig.aero import bag_set as bs, closed_loop_margin as clm, robust_flutter as rf, suppression as S
from rig.model import configurations as cf


@pytest.fixture(scope="module")
def setup(prm):
    from rig.aero import ironbird

    aero = ironbird.aero_parameters(prm.source)
    speeds = np.linspace(aero["speed_min"], aero["speed_max"], int(aero["speed_count"]))
    return ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], speeds)


def _loop(setup, prm, config):
    import rig

    a = rig.build_article(prm, config)
    basis, _, fit = setup.aeroelastic(a)
    return clm.loop_model(a, basis, fit), basis, fit, a


@pytest.fixture(scope="module")
def nominal(setup, prm, configs):
    return _loop(setup, prm, configs[0])


class ZeroLaw(clm.Schedule):
    """The open loop as a 'law' (no states, zero gain), a design limit above ``limit`` m/s."""

    def __init__(self, density, limit=math.inf):
        from rig.experiment import DiscreteController

        self.name, self.density, self.designs, self.limit = "zero", float(density), 0, limit
        self.law = DiscreteController(np.zeros((0, 0)), np.zeros((0, 4)), np.zeros((2, 0)), np.zeros((2, 4)), S.DT, name="zero")

    def __call__(self, speed):
        self.designs += 1
        if speed > self.limit:
            raise S.DesignLimitError(f"zero above {self.limit} m/s")
        return self.law


def test_with_the_open_loop_the_crossing_is_the_p_methods(setup, nominal):
    """With no control the sampled loop's poles are the p-method's, so the scan and its dyadic
    bisection land on the open loop's flutter speed (to the bisection's last bracket)."""
    em, basis, fit, _ = nominal
    want = rf.Problem(basis, fit, setup.density, setup.speeds, {basis.names[0]: 0.0}).flutter_speed(0.0)[0]
    c = clm.flutter(em, ZeroLaw(setup.density))
    assert c.status == clm.CROSSING and c.speed - c.top == pytest.approx(clm.REFINE_M_S)
    assert c.top - 2e-3 <= want <= c.speed + 2e-3, (c, want)
    assert 0.6 < c.frequency_hz < 0.8  # the fore-aft pendulum


def test_a_design_limit_ends_the_search_and_is_no_flutter_speed(setup, nominal):
    em = nominal[0]
    c = clm.flutter(em, ZeroLaw(setup.density, limit=29.5))  # below the open loop's 31.13 m/s
    assert (c.status, c.top) == (clm.DESIGN_LIMIT, 29.0) and math.isnan(c.speed) and c.value == math.inf
    low = clm.flutter(em, ZeroLaw(setup.density), speeds=[31.5, 32.0])
    assert low.status == clm.UNSTABLE_LOW and low.value == 31.5


def test_fs_lqg_nominal_leaves_configuration_3_growing_just_above_its_open_loop(setup, prm, configs, nominal):
    """The law designed on configuration 0 sees a stable plant below 31.13 m/s, so configuration 3
    (open loop 29.77 m/s) flutters with it just above its own open loop: the crossing is bracketed
    (growing at its speed with the law designed there, decaying at the top below it)."""
    em3, basis3, fit3, _ = _loop(setup, prm, configs[3])
    law = clm.Schedule("FS-LQG-nominal", nominal[0], setup.density)
    c = clm.flutter(em3, law)
    open3 = rf.Problem(basis3, fit3, setup.density, setup.speeds, {basis3.names[0]: 0.0}).flutter_speed(0.0)[0]
    assert c.status == clm.CROSSING and open3 < c.speed < 31.13
    assert clm.growth(em3, law, c.speed)[0] > 0 >= clm.growth(em3, law, c.top)[0]
    designs = law.designs
    clm.flutter(em3, law)
    assert law.designs == designs  # the designs are cached by speed


def test_only_laws_designed_on_one_model_are_offered(nominal, setup):
    for bad in (["FS-LQG"], ["FS-Hinf", "FS-Hinf"], ["LQG"]):
        with pytest.raises(clm.ClosedLoopMarginError, match="controllers"):
            clm.check_controllers(bad)
    with pytest.raises(clm.ClosedLoopMarginError, match="FS-LQG"):
        clm.Schedule("FS-LQG", nominal[0], setup.density)
    assert clm.check_controllers(clm.LAWS) == clm.LAWS


def test_with_the_open_loop_the_sets_worst_case_is_the_open_loops(setup, prm, configs, nominal):
    """The closed-loop search with no control over the repeated set (a coarse search) finds the
    open loop's worst member and speed (the same search on the same members), and no first-stage
    member below it."""
    import rig

    _, basis, fit, a0 = nominal
    members = bs.Members(basis, rig.normal_modes(a0.model, a0.qpos_eq), fit, setup.density, setup.speeds, prm)
    rep = bs.BagSet(cf.sandbag_ranges(configs), prm, "repeated")
    opts = dict(n_random=0, step=0.5, min_step=0.5, starts=1)
    ol = bs.worst_case(members, rep, None, **opts)
    cl = clm.worst_case(members, nominal[0], ZeroLaw(setup.density), rep, **opts)
    assert bs.key(cl.member) == bs.key(ol.member)
    assert cl.worst.top - 2e-3 <= ol.robust_speed <= cl.worst.speed + 2e-3
    # bisected against the members' interpolated crossings: the growth rate is curved in speed, the
    # linear interpolation over a 1 m/s bracket 0.09 m/s low at the worst member
    interpolated = min(c.value for _, c in cl.samples)
    assert interpolated <= cl.worst.value <= interpolated + 0.15
    assert cl.nominal.status == clm.CROSSING and cl.worst.speed < cl.nominal.speed


def test_the_verdicts_on_crossings_and_bounds():
    from rig.campaign.flutter_margin_closed_loop import judged

    rows = [(0, "x", math.nan, math.nan, clm.DESIGN_LIMIT, 44.0), (3, "x", 30.0, 0.7, clm.CROSSING, 29.99)]
    assert judged(29.0, rows)[:3] == (3, 30.0, clm.CROSSING) and judged(29.0, rows)[4:] == (True, True)
    assert judged(26.0, rows)[4:] == (True, False) and judged(31.0, rows)[4] is False
    bounds = [(0, "x", math.nan, math.nan, clm.DESIGN_LIMIT, 44.0), (1, "x", math.nan, math.nan, clm.STABLE_TOP, 70.0)]
    assert judged(29.0, bounds)[4:] == (True, False)  # below 0.9 x 44: outside 10 % whatever the flutter above 44
    assert judged(41.0, bounds)[4:] == (True, "")  # the bound does not decide
    assert judged(50.0, bounds)[4] == ""
    assert judged(math.nan, rows)[4:] == ("", "")


def test_the_command_refuses_a_bad_controller_before_any_work(tmp_path, capsys):
    from rig.experiments import montecarlo

    with pytest.raises(SystemExit) as e:
        montecarlo.main(["--wind-tunnel", "--samples", "1", "--speed", "30", "--controllers", "FS-LQG", "--out", str(tmp_path)])
    assert e.value.code == 2 and "FS-LQG" in capsys.readouterr().err and not any(tmp_path.iterdir())
    assert montecarlo.main(["--wind-tunnel", "--samples", "1", "--speed", "30", "--controllers", "FS-Hinf",
                            "--flutter-uncertainty", "twin", "--out", str(tmp_path)]) == 2
    assert "bag-set" in capsys.readouterr().err and not any(tmp_path.iterdir())


@pytest.mark.slow
def test_fs_lqg_nominals_worst_case_is_at_or_below_a_grid_over_the_repeated_set(setup, prm, configs, nominal):
    """Brute force on a 3 x 3 x 3 grid of the repeated set: no member's closed-loop flutter speed
    with FS-LQG-nominal lies below the search's worst case."""
    import rig

    _, basis, fit, a0 = nominal
    members = bs.Members(basis, rig.normal_modes(a0.model, a0.qpos_eq), fit, setup.density, setup.speeds, prm)
    rep = bs.BagSet(cf.sandbag_ranges(configs), prm, "repeated")
    law = clm.Schedule("FS-LQG-nominal", nominal[0], setup.density)
    r = clm.worst_case(members, nominal[0], law, rep)
    grid = np.array(np.meshgrid(*[np.linspace(0, 1, 3)] * 3, indexing="ij")).reshape(3, -1).T
    brute = min(clm.flutter(clm.with_basis(nominal[0], members.member(rep.configuration(u))), law).value for u in grid)
    assert r.worst.value <= brute, (r.worst, brute)


@pytest.mark.slow
def test_the_command_writes_the_closed_loop_margin_beside_the_open_loops(tmp_path):
    """``ironbird montecarlo --wind-tunnel --controllers FS-LQG-nominal`` on two configurations,
    two draws and the repeated set: the four closed-loop tables, with units in their columns."""
    import csv

    from rig.campaign.flutter_margin import FlutterMonteCarloSpec, run_flutter_montecarlo

    r = run_flutter_montecarlo(FlutterMonteCarloSpec(out=tmp_path, samples=2, speed=30.0, config_ids=(0, 3),
                                                     structures=("repeated",), controllers=("FS-LQG-nominal",)))
    rows = list(csv.DictReader(open(tmp_path / "robust_flutter_closed_loop.csv")))
    assert len(rows) == 1 and rows[0]["controller"] == "FS-LQG-nominal" and rows[0]["worst_member"]
    cfg = list(csv.DictReader(open(tmp_path / "flutter_configurations_closed_loop.csv")))
    assert [c["config"] for c in cfg] == ["0", "3"]
    assert float(rows[0]["robust_speed_m_s"]) <= min(float(c["flutter_speed_m_s"] or "inf") for c in cfg)
    draws = list(csv.DictReader(open(tmp_path / "montecarlo_flutter_closed_loop.csv")))
    assert len(draws) == 2 and {"flutter_speed_m_s", "stable_at_speed"} <= set(draws[0])
    assert (tmp_path / "montecarlo_flutter_closed_loop_summary.csv").exists() and r.closed_rows
