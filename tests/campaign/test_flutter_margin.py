"""``ironbird montecarlo --wind-tunnel``: the draws' flutter, the configurations' and the robust margin."""

import csv

import numpy as np
import pytest

from rig.campaign import flutter_margin as fm


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("argv, needle", [
    (["--samples", "2", "--speed", "30"], "--speed goes with --wind-tunnel"),
    (["--samples", "2", "--wind-tunnel"], "needs --speed"),
    (["--samples", "2", "--wind-tunnel", "--speed", "500"], "--speed 500.0 m/s"),
    (["--samples", "2", "--wind-tunnel", "--speed", "nan"], "--speed nan m/s"),
    (["--samples", "2", "--flutter-uncertainty", "twin"], "--speed goes with --wind-tunnel"),
])
def test_wind_tunnel_montecarlo_refuses_bad_input_before_any_work(tmp_path, capsys, argv, needle):
    from rig.experiments import montecarlo

    out = tmp_path / "mc"
    assert montecarlo.main(argv + ["--out", str(out)]) == 2
    assert needle in capsys.readouterr().err
    assert not out.exists()


def test_flutter_montecarlo_writes_the_draws_and_the_margin(tmp_path, prm, configs):
    from rig.model.configurations import random_configurations

    spec = fm.FlutterMonteCarloSpec(out=tmp_path, samples=2, speed=30.5, draw_seed=7, config_ids=(0, 3), structures=("repeated",),
                                    uncertainty="bags")
    res = fm.run_flutter_montecarlo(spec)
    rows = read(tmp_path / "montecarlo_flutter.csv")
    assert tuple(rows[0]) == fm.DRAW_HEADER and len(rows) == 2 * len(fm.INSTABILITIES)
    drawn = random_configurations(configs, prm, 2, 7)  # the Monte Carlo's own sampler, same seed
    for r in rows:
        bags = {b.wing: b for b in drawn[int(r["draw"])].sandbags}
        assert float(r["left_mass_kg"]) == pytest.approx(bags["left"].mass if "left" in bags else 0.0)
        assert (r["stable_at_speed"] == "True") == (r["flutter_speed_m_s"] == "" or float(r["flutter_speed_m_s"]) > 30.5)
    wing = [float(r["flutter_speed_m_s"]) for r in rows if r["instability"] == "wing"]
    assert all(float(r["flutter_frequency_hz"]) >= 2.0 for r in rows if r["instability"] == "wing")
    summary = {r["instability"]: r for r in read(tmp_path / "montecarlo_flutter_summary.csv")}
    assert float(summary["wing"]["p0_flutter_speed_m_s"]) == pytest.approx(min(wing), rel=1e-5)
    assert float(summary["wing"]["fraction_stable_at_speed"]) == 1.0
    robust = {r["instability"]: r for r in read(tmp_path / "robust_flutter.csv")}
    cfg = {(r["config"], r["instability"]): float(r["flutter_speed_m_s"]) for r in read(tmp_path / "flutter_configurations.csv")}
    for name, r in robust.items():
        assert float(r["robust_speed_m_s"]) <= float(r["nominal_speed_m_s"])
        assert float(r["nominal_speed_m_s"]) == pytest.approx(cfg[("0", name)], abs=0.01)  # the margin's nominal is cfg 0's p-method
        low = min(cfg[("0", name)], cfg[("3", name)])
        assert r["at_or_below_every_configuration"] == str(float(r["robust_speed_m_s"]) <= low)
    assert res.robust[("wing", "repeated")].delta == 1.0  # every measured U is negative: the heavy side
    # The margin's U is the rule asked for, written beside it.
    from rig.analysis import mode_uncertainty as mu

    used = {r["mode"]: float(r["U"]) for r in read(tmp_path / "flutter_uncertainty.csv")}
    assert used == pytest.approx(mu.flutter_U(res.uncertainty), rel=1e-4) and "suspension_z" in used
    assert all(r["uncertainty"] == "bags" and r["worst_member"] == "" for r in robust.values())
    assert res.robust[("first", "repeated")].modes == ("left_bags", "right_bags")  # the bag family's channels
    # Each configuration beside its own matrices on the nominal's modes (the family's representation of it).
    rows = {(r["config"], r["instability"]): r for r in read(tmp_path / "flutter_configurations.csv")}
    assert float(rows[("3", "first")]["fitted_delta"]) == 1.0  # the largest moment: delta = tau / tau_max
    for r in rows.values():
        assert float(r["nominal_modes_flutter_speed_m_s"]) == pytest.approx(float(r["flutter_speed_m_s"]), rel=0.005)


def test_the_default_margin_is_the_bag_sets_worst_member_with_its_ranges(tmp_path, configs):
    """The parameter file's rule, ``bag-set``: flutter_uncertainty.csv holds the set's ranges (the
    sampler's), the margin names its worst member (the repeated set: one bag on both wings), and a
    configuration's set member is its own matrices on the nominal modes (no fitted delta)."""
    from rig.analysis import mode_uncertainty as mu
    from rig.model.configurations import sandbag_ranges

    spec = fm.FlutterMonteCarloSpec(out=tmp_path, samples=1, speed=30.0, config_ids=(0, 3), structures=("repeated",))
    res = fm.run_flutter_montecarlo(spec)
    ranges = {r["quantity"]: (float(r["min"]), float(r["max"])) for r in read(tmp_path / "flutter_uncertainty.csv")}
    assert ranges == sandbag_ranges(configs)
    robust = {r["instability"]: r for r in read(tmp_path / "robust_flutter.csv")}
    cfg = {(r["config"], r["instability"]): r for r in read(tmp_path / "flutter_configurations.csv")}
    for name, r in robust.items():
        assert r["uncertainty"] == mu.flutter_rule() == "bag-set" and r["bound"] == "upper"
        left, right = r["worst_member"].split("; ")
        assert left.startswith("left ") and left[5:] == right[6:]  # the same bag on both wings
        assert float(r["robust_speed_m_s"]) < float(r["nominal_speed_m_s"])
        assert res.robust[(name, "repeated")].member is not None
        assert cfg[("3", name)]["fitted_delta"] == ""
        assert cfg[("3", name)]["family_flutter_speed_m_s"] == cfg[("3", name)]["nominal_modes_flutter_speed_m_s"]


def test_suspension_U_brings_the_pendulum_margin_to_configuration_3_and_leaves_the_wing_flutter(tmp_path):
    """The twin's U on the suspension modes (heave's above all) moves the first instability's worst
    case from over 3 % above configuration 3's flutter speed to within 1 % of it; the wings' flutter
    does not see the pendulum modes' frequencies."""
    rows = {}
    for rule in ("thesis", "twin"):
        spec = fm.FlutterMonteCarloSpec(out=tmp_path / rule, samples=1, speed=30.0, config_ids=(0, 3), structures=("repeated",),
                                        uncertainty=rule)
        rows[rule] = {r["instability"]: r for r in read(fm.run_flutter_montecarlo(spec).files[1])}
    below = {k: float(r["first"]["robust_below_lowest_pct"]) for k, r in rows.items()}
    assert all(r["first"]["lowest_configuration"] == "3" for r in rows.values())
    assert below["thesis"] < -3 and abs(below["twin"]) < 1
    assert float(rows["twin"]["first"]["robust_speed_m_s"]) < 0.97 * float(rows["thesis"]["first"]["robust_speed_m_s"])
    assert float(rows["twin"]["wing"]["robust_speed_m_s"]) == pytest.approx(float(rows["thesis"]["wing"]["robust_speed_m_s"]), rel=0.005)


def test_unknown_uncertainty_rule_is_refused_before_any_work(tmp_path):
    with pytest.raises(fm.FlutterMonteCarloError, match="uncertainty 'both'"):
        fm.run_flutter_montecarlo(fm.FlutterMonteCarloSpec(out=tmp_path / "x", samples=1, speed=30.0, uncertainty="both"))
    assert not (tmp_path / "x").exists()


def _seven(out, rule=None):
    fm.run_flutter_montecarlo(fm.FlutterMonteCarloSpec(out=out, samples=5, speed=30.0, uncertainty=rule))
    return {(r["instability"], r["structure"]): r for r in read(out / "robust_flutter.csv")}


@pytest.fixture(scope="module")
def seven(tmp_path_factory):
    return _seven(tmp_path_factory.mktemp("seven"))  # the default rule, bag-set


@pytest.fixture(scope="module")
def seven_bags(tmp_path_factory):
    return _seven(tmp_path_factory.mktemp("seven_bags"), "bags")


@pytest.mark.slow
@pytest.mark.parametrize("key", [("first", "repeated"), ("first", "independent"), ("wing", "repeated"), ("wing", "independent")])
def test_the_bag_sets_worst_case_is_at_or_below_every_configuration_and_every_draw(seven, key):
    assert seven[key]["uncertainty"] == "bag-set" and seven[key]["at_or_below_every_configuration"] == "True"
    if key[1] == "independent":  # the draws are members of the independent set: none may lie below its worst case
        assert float(seven[key]["fraction_draws_below_robust"]) == 0.0


@pytest.mark.slow
def test_the_bag_sets_pendulum_margin_is_within_10_percent_of_the_lowest_configuration(seven):
    for s in ("repeated", "independent"):
        assert seven[("first", s)]["within_10pct_of_lowest"] == "True"


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="README, the article in air: the set holds the heaviest bag at the aft-most chord on both "
                   "wings at once, a loading no configuration comes near; its wing flutter lies more than 10 % below "
                   "configuration 3's")
@pytest.mark.parametrize("structure", ["repeated", "independent"])
def test_the_bag_sets_wing_margin_is_within_10_percent_of_the_lowest_configuration(seven, structure):
    assert seven[("wing", structure)]["within_10pct_of_lowest"] == "True"


@pytest.mark.slow
def test_the_bags_family_is_within_10_percent_and_its_independent_wing_margin_bounds_every_configuration(seven_bags):
    for r in seven_bags.values():
        assert r["within_10pct_of_lowest"] == "True", r
    assert seven_bags[("wing", "independent")]["at_or_below_every_configuration"] == "True"


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="README, the article in air: the bag matrices' family fitted on tau averages the "
                   "bags' chord positions, so its repeated delta cannot reach configuration 3's trailing-edge bag (wing); "
                   "configuration 3's pendulum flutter lies 0.4 % below the family's at delta = 1, the fit's residual (first)")
@pytest.mark.parametrize("key", [("wing", "repeated"), ("first", "repeated"), ("first", "independent")])
def test_the_bags_family_at_or_below_every_configuration(seven_bags, key):
    assert seven_bags[key]["at_or_below_every_configuration"] == "True"
