"""The flutter campaign (``ironbird campaign --wind-tunnel``): the bracket search, the CSV,
content addressing (a rerun reuses every run), bad input refused before any work."""

import csv
import math
from pathlib import Path

import pytest

from rig import cli
from rig.aero import wind_tunnel as wt
from rig.campaign import flutter_campaign as fc


def read_csv(path: Path) -> list[dict]:
    with path.open() as fh:
        return list(csv.DictReader(fh))


def point(speed, status, growth, frequency=0.7, seed=None, run_status=""):
    return {"point": {"speed_m_s": speed, **({} if seed is None else {"seed": seed})}, "status": status,
            "growth_rate_1_s": growth, "frequency_hz": frequency, "run_status": run_status}


def series(**kw):
    return fc.Series(0, "truth", "none", 30.0, kw.pop("prediction", 30.0), kw.pop("predicted_stable", False), **kw)


# ---------------------------------------------------------------- the search (no simulation)

def test_first_pair_straddles_the_prediction_or_spans_a_stable_loop():
    assert series(prediction=40.0).next_speeds() == [38.8, 41.2]
    assert series(prediction=None, predicted_stable=True).next_speeds() == [36.0, 60.0]  # 1.2 V_f and 2 V_f
    assert series(prediction=None).next_speeds() == [29.1, 30.9]  # no model prediction: around V_f


def test_a_law_is_first_run_just_above_the_open_loops_flutter_and_bracketed_from_below():
    law = fc.Series(0, "truth", "FS-LQG", 30.0, None, True)
    assert law.next_speeds() == [31.5, 36.0]  # 1.05 V_f, then 1.2 V_f
    law.points = [point(31.5, "stopped by the interlock (growing response)", 0.02), point(36.0, "decaying", -0.04)]
    assert law.next_speeds() == [] and law.next_runs() == [(31.5, 2), (31.5, 3)]  # a law's growth verdict: the vote first
    law.points += [point(31.5, "growing", 0.03, seed=2), point(31.5, "stopped by the interlock (growing response)", 0.01, seed=3)]
    (v,) = law.next_speeds()
    assert v == pytest.approx(round(31.5 / 1.15, 3))  # unstable at the lowest speed: below it, not above 36
    law.points.append(point(v, "decaying", -0.03))
    assert law.bracket() == (v, 31.5)  # the lowest crossing, not the stable window above


def test_both_below_extends_toward_the_secant_zero_within_3_to_15_percent():
    s = series()
    s.points = [point(29.1, "decaying", -0.04), point(30.9, "decaying", -0.02)]
    (v,) = s.next_speeds()
    assert v == pytest.approx(round(1.02 * 32.7, 3))  # secant zero 32.7 m/s, aimed 2 % past it
    s.points = [point(29.1, "decaying", -0.04), point(30.9, "decaying", -0.039)]
    assert s.next_speeds() == [round(1.15 * 30.9, 3)]  # a far zero: the 15 % step
    s.points = [point(29.1, "growing", 0.02), point(30.9, "stopped by the interlock", math.nan)]
    assert s.next_speeds() == [round(29.1 / 1.15, 3)]  # above at both: down by 15 %


def test_a_wide_bracket_is_narrowed_a_tight_one_ends_the_search():
    s = series(prediction=None, predicted_stable=True)
    s.points = [point(36.0, "decaying", -0.03), point(60.0, "growing", 0.09)]
    (v,) = s.next_speeds()
    assert v == pytest.approx(42.0)  # the secant's zero of the pair
    s.points.append(point(v, "growing", 0.001))
    assert s.next_speeds() == [41.1]  # 42 / 36 > 1.07: the secant's zero (41.8), kept 15 % of the bracket inside it
    s.points.append(point(41.1, "decaying", -0.004))
    assert s.next_speeds() == []  # 42 / 41.1 < 1.07 (and the fourth run)
    assert s.result()[3] == pytest.approx(41.1 + 0.9 * 0.8) and s.result()[5] == fc.CROSSING


def test_result_interpolates_the_growth_rate_zero_as_the_tunnel_does():
    s = series()
    s.points = [point(30.9, "growing", 0.02, 0.70), point(29.1, "decaying", -0.02, 0.68)]
    row = s.result()
    assert row[3] == pytest.approx(wt.tunnel_crossing([29.1, 30.9], [-0.02, 0.02], ["decaying", "growing"]))
    assert row[3] == pytest.approx(30.0) and row[4] == pytest.approx(0.69) and row[5] == fc.CROSSING
    s.points = [point(29.1, "decaying", -0.02), point(30.9, "stopped by the interlock", math.nan)]
    assert s.result()[3] == 30.9 and s.result()[5].startswith("bracket top")


def test_a_decay_to_the_laws_floor_is_below_flutter_with_no_rate_to_interpolate():
    from rig.aero.law_on import AT_FLOOR, FELL_TO_FLOOR

    s = series()
    s.points = [point(29.1, "decaying", -0.04), point(30.9, AT_FLOOR, math.nan)]
    assert s.known() == s.points[:1]  # not identified: no side
    s.points = [point(29.1, "decaying", -0.04), point(30.9, FELL_TO_FLOOR, math.nan)]
    assert s.known() == s.points and s.next_speeds() == [round(1.15 * 30.9, 3)]  # below, no secant: the 15 % step
    s.points.append(point(35.0, "growing", 0.02))
    assert s.bracket() == (30.9, 35.0)
    assert s.result()[3] == 35.0 and s.result()[5].startswith("bracket top")  # no rate at 30.9 to interpolate on


def test_an_unidentified_speed_is_not_run_again_the_search_steps_short_of_it():
    from rig.aero.law_on import AT_FLOOR

    law = fc.Series(0, "emulated", "FS-LQG", 31.13, None, True)
    law.points = [point(32.689, "decaying", -0.31), point(37.359, "decaying", -0.9), point(42.963, AT_FLOOR, math.nan)]
    (v,) = law.next_speeds()  # the 15 % step from 37.359 is 42.963 again: the middle instead
    assert v == pytest.approx(round(math.sqrt(37.359 * 42.963), 3)) and 37.359 < v < 42.963
    law.points.append(point(v, "decaying", -0.5))
    assert law.next_speeds() == []  # the fourth run
    assert law.result()[3] == v and law.result()[5] == (f"lower bound (stable up to {v:.4g} m/s, 4 runs; "
                                                        f"42.96 m/s {AT_FLOOR})")
    law.max_runs = 6  # with more runs: halfway again (42.963 / v > 1.07), then too close to step
    (w,) = law.next_speeds()
    assert w == pytest.approx(round(math.sqrt(v * 42.963), 3))
    law.points.append(point(w, "decaying", -0.3))
    assert law.next_speeds() == []
    low = series()  # unstable at the lowest speed, an unidentified one below it
    low.points = [point(30.0, "growing", 0.02), point(30.9, "growing", 0.03), point(27.8, AT_FLOOR, math.nan)]
    (v,) = low.next_speeds()
    assert v == pytest.approx(round(math.sqrt(30.0 * 27.8), 3))


def test_no_instability_up_to_the_maximum_is_a_lower_bound():
    s = series(prediction=None, predicted_stable=True)
    s.points = [point(36.0, "decaying", -0.05), point(60.0, "decaying", -0.01)]
    assert s.next_speeds() == []
    row = s.result()
    assert row[3] == 60.0 and row[4] == "" and row[5].startswith("lower bound (stable up to 60 m/s, the search's maximum")
    s = series(max_runs=2)
    s.points = [point(29.1, "decaying", -0.04), point(30.9, "decaying", -0.02)]
    assert s.next_speeds() == [] and s.result()[5] == "lower bound (stable up to 30.9 m/s, 2 runs)"


def test_a_laws_design_limit_ends_the_search_with_a_lower_bound():
    s = series(prediction=None, predicted_stable=True)
    s.controller = "FS-Hinf"
    s.points = [point(32.7, "decaying", -0.08), point(37.4, "decaying", -0.09)]
    assert s.next_speeds() == [43.01]
    s.design_limit = 49.7
    assert s.next_speeds() == []
    assert s.result()[3] == 37.4 and s.result()[5] == "lower bound (stable up to 37.4 m/s, no FS-Hinf design at 49.7 m/s)"


GROWTH_STOP = "stopped by the interlock (growing response)"


def law(seed=1):
    return fc.Series(0, "truth", "FS-Hinf-set", 30.0, None, True, seed=seed)


def test_a_law_on_growth_verdict_asks_the_next_two_seeds_at_its_speed():
    s = law()
    s.points = [point(31.5, GROWTH_STOP, 0.03, run_status="aborted: growing response: ..."), point(36.0, "decaying", -0.5)]
    assert s.next_runs() == [(31.5, 2), (31.5, 3)] and s.next_speeds() == []
    s = law(seed=5)  # the campaign's seed s: s+1 and s+2
    s.points = [point(31.5, "decaying", -0.2, seed=5), point(36.0, "growing", 0.02, seed=5)]
    assert s.next_runs() == [(36.0, 6), (36.0, 7)]
    s.points.append(point(36.0, "decaying", -0.1, seed=6))
    assert s.next_runs() == [(36.0, 7)]  # only the missing one


def test_an_outvoted_growth_is_the_decaying_side_and_the_search_moves_up():
    s = law()
    s.points = [point(31.5, GROWTH_STOP, 0.03), point(36.0, "decaying", -0.04),
                point(31.5, "decaying", -0.5, seed=2), point(31.5, "decaying", -0.3, seed=3)]
    assert s.known()[0]["growth_rate_1_s"] == -0.3  # the decaying majority's upper median
    (v,) = s.next_speeds()  # both below: up past 36, toward the secant's zero of (31.5, -0.3), (36, -0.04)
    assert v == pytest.approx(round(1.02 * (31.5 + 4.5 * 0.3 / 0.26), 3)) and s.next_runs() == [(v, 1)]
    s.max_runs = 2
    assert s.next_runs() == []  # max_runs counts speeds: 2, not the 4 records
    assert s.result()[3] == 36.0 and s.result()[5] == ("lower bound (stable up to 36 m/s, 2 speeds); "
                                                       "votes: 31.5 m/s growing in 1 of 3 seeds: decaying")


def test_a_confirmed_growth_stays_growing_and_its_rate_is_the_majoritys():
    s = law()
    s.points = [point(30.0, "decaying", -0.2, frequency=0.6), point(31.5, "growing", 0.03, frequency=0.7),
                point(31.5, "growing", 0.05, frequency=0.8, seed=2), point(31.5, "decaying", -0.4, seed=3)]
    assert s.pending() == [] and s.bracket() == (30.0, 31.5)
    row = s.result()  # the growing pair's upper median, +0.05: the zero at 30 + 1.5 x 0.2 / 0.25
    assert row[3] == pytest.approx(31.2) and row[4] == pytest.approx(0.76)
    assert row[5] == f"{fc.CROSSING}; votes: 31.5 m/s growing in 2 of 3 seeds: growing"
    from rig.report.flutter_campaign import gain_pct

    assert gain_pct(row, (0, "truth", "none", 30.0, 0.7, fc.CROSSING)) == "+4.0 %"  # the report reads a voted crossing
    s.points[-2] = point(31.5, "stopped by the interlock", math.nan, seed=2, run_status="aborted: armature gust_left hit its stroke limit")
    row = s.result()  # a stop has no rate to interpolate on: seed 1's fitted +0.03 stands for the speed
    assert row[3] == pytest.approx(30 + 1.5 * 0.2 / 0.23) and row[5] == f"{fc.CROSSING}; votes: 31.5 m/s growing in 2 of 3 seeds: growing"


def test_a_record_not_identified_casts_no_vote_and_a_tie_is_growing():
    from rig.aero.law_on import AT_FLOOR

    s = law()
    s.points = [point(30.0, "decaying", -0.2), point(31.5, "growing", 0.03),
                point(31.5, "decaying", -0.4, seed=2), point(31.5, AT_FLOOR, math.nan, seed=3)]
    assert s.bracket() == (30.0, 31.5) and s.votes() == "31.5 m/s growing in 1 of 3 seeds (1 not identified): growing"


def test_the_open_loop_and_an_amplitude_stop_are_not_voted():
    s = series()
    s.points = [point(29.1, "decaying", -0.04), point(30.9, GROWTH_STOP, 0.02)]
    assert s.pending() == [] and s.next_runs() == [] and s.result()[5] == fc.CROSSING
    s = law()
    s.points = [point(31.5, "decaying", -0.3), point(36.0, "stopped by the interlock", math.nan,
                                                      run_status="aborted: accelerometer 2 saturated for 0.050 s within 0.5 s (t = 3 s)")]
    assert s.pending() == [] and s.next_runs() == [(round(31.5 + 0.5 * 4.5, 3), 1)]  # narrowed, no vote
    s.points = [point(31.5, "decaying", -0.3), point(36.0, "decaying", -0.2)]
    assert s.pending() == []  # a decaying verdict is not voted


def test_a_rerun_on_the_stored_points_asks_for_the_same_runs_and_nothing_new():
    def oracle(v, seed):  # growth from a fit in seed 1 up to 40 m/s (noise), real flutter at 41
        g = 0.02 if v >= 41 else 0.01 if seed == 1 else -0.3
        return point(v, "growing" if g > 0 else "decaying", g, seed=seed)

    def walk(store):
        s, asked = law(), []
        s.max_runs = 8
        while runs_ := s.next_runs():
            asked += runs_
            s.points += [store.setdefault(r, oracle(*r)) for r in runs_]
        return s, asked

    store = {}
    first, asked = walk(store)
    assert any(seed > 1 for _, seed in asked) and 40 < first.result()[3] <= 41.5
    n = len(store)
    again, asked_again = walk(store)
    assert asked_again == asked and len(store) == n and again.result() == first.result()


def test_a_votes_runs_are_keyed_by_their_seed_and_the_campaign_seeds_keys_unchanged(tmp_path):
    spec = fc.FlutterCampaignSpec(out=tmp_path / "fc", configs=[0], modes=["truth"], controllers=["none", "FS-LQG"])
    inputs = fc.check(spec)
    s = fc.Series(0, "truth", "FS-LQG", 30.0, None, True)
    pt, key = fc.point_spec(s, 31.5, spec, inputs)
    assert (pt, key) == fc.point_spec(s, 31.5, spec, inputs, 1) and pt["seed"] == 1 and "_s" not in key
    pt2, key2 = fc.point_spec(s, 31.5, spec, inputs, 2)
    assert pt2["seed"] == 2 and key2.startswith("cfg0_truth_FS-LQG_31p5_s2_") and key2[-16:] != key[-16:]
    assert fc.manifest(spec, inputs)["search"]["law_on_vote"]["seeds"] == 3


# ---------------------------------------------------------------- one series on the rig

QUICK = ["campaign", "--wind-tunnel", "--configs", "0", "--modes", "truth", "--controllers", "none", "--decay", "12",
         "--max-runs", "2", "--workers", "1"]


def test_quick_campaign_csv_reuse_and_refusals(tmp_path, capsys):
    out = tmp_path / "fc"
    assert cli.main(QUICK + ["--out", str(out)]) == 0
    rows = read_csv(out / "flutter_campaign.csv")
    assert list(rows[0]) == list(fc.HEADER)
    (row,) = rows
    assert (row["config"], row["mode"], row["controller"], row["method"]) == ("0", "truth", "none", fc.CROSSING)
    runs_ = read_csv(out / "wind_tunnel.csv")
    assert runs_[0]["status"] == "decaying"
    assert runs_[1]["status"] in ("growing", "stopped by the interlock (growing response)")
    lo, hi = (float(r["speed_m_s"]) for r in runs_)
    v, f = float(row["flutter_speed_m_s"]), float(row["flutter_frequency_hz"])
    assert lo < v < hi and 0.6 < f < 0.8
    p = next((out / "predictions").glob("cfg0_*.json")).read_text()
    v_f = float(p.split('"v_f": ')[1].split(",")[0])
    assert abs(v / v_f - 1) < 0.02  # the tunnel's crossing against the p-method (README: 0.06 % with 20 s decays)
    assert sorted(q.suffix for q in (out / "runs").iterdir()) == [".h5", ".h5", ".json", ".json"]
    assert "| 0 | " in (out / "flutter_campaign.md").read_text()

    before = (out / "flutter_campaign.csv").read_text()
    capsys.readouterr()
    assert cli.main(QUICK + ["--out", str(out)]) == 0  # the same specification: every run reused
    assert "0 runs ran, 2 reused" in capsys.readouterr().out
    assert (out / "flutter_campaign.csv").read_text() == before

    assert cli.main(QUICK[:-6] + ["--decay", "11", "--out", str(out)]) == 2  # another run length: another folder
    assert "another specification" in capsys.readouterr().err
    for bad, says in ((["--controllers", "FS-nope"], "FS-nope"), (["--decay", "-1"], "-1"), (["--max-runs", "1"], "--max-runs 1"),
                      (["--scheduler", "nowhere"], "nowhere")):
        fresh = tmp_path / f"bad{len(says)}"
        assert cli.main(["campaign", "--wind-tunnel", "--out", str(fresh)] + bad) == 2
        assert says in capsys.readouterr().err and not fresh.exists()
    for bad in (["--configs", "9"], ["--modes", "air"]):
        with pytest.raises(SystemExit) as exc:
            cli.main(["campaign", "--wind-tunnel", "--out", str(tmp_path / "argp")] + bad)
        assert exc.value.code == 2
    assert not (tmp_path / "argp").exists()


# ---------------------------------------------------------------- the whole campaign (slow)

@pytest.fixture(scope="module")
def full_campaign(tmp_path_factory):
    """All configurations x both modes x every loop on 2 workers (README: the table and its time).
    ``IRONBIRD_FLUTTER_CAMPAIGN_OUT``: a folder to run it in (resumed: a finished campaign's runs are
    reused, so the tests judge a folder made by ``ironbird campaign --wind-tunnel --workers 2``)."""
    import os

    given = os.environ.get("IRONBIRD_FLUTTER_CAMPAIGN_OUT")
    out = Path(given) if given else tmp_path_factory.mktemp("flutter_campaign")
    assert cli.main(["campaign", "--wind-tunnel", "--workers", "2", "--out", str(out)]) == 0
    return out, read_csv(out / "flutter_campaign.csv")


@pytest.mark.slow
def test_full_flutter_campaign_every_series_found_and_the_open_loop_on_the_p_method(full_campaign):
    import json

    out, rows = full_campaign
    assert len(rows) == 7 * 2 * len(fc.default_controllers())
    unfound = [r for r in rows if r["method"].startswith(("failed", "not identified", "no bracket", "upper bound"))]
    assert not unfound, unfound
    # Issue 17's safety target: no run above flutter ends without the interlock stopping it.
    unstopped = [r["run_key"] for r in read_csv(out / "wind_tunnel.csv") if r["status"] == "growing"]
    assert not unstopped, unstopped
    v_f = {p["config"]: p["v_f"] for p in (json.loads(q.read_text()) for q in (out / "predictions").glob("*.json"))}
    for r in rows:
        if r["controller"] == "none" and r["mode"] == "truth":
            assert r["method"] == fc.CROSSING
            assert abs(float(r["flutter_speed_m_s"]) / v_f[int(r["config"])] - 1) < 0.01, r  # README: within 0.1 %


# Issue 17's two designs: an LQG and a robust one. FS-LQG-nominal and FS-Hinf-nominal are kept as
# comparisons (FS-Hinf-nominal, the earlier FS-Hinf, reads +0.4 % in configuration 3's truth: README).
TARGET_LAWS = ("FS-LQG", "FS-Hinf")


@pytest.mark.slow
def test_issue_targets_suppression_20_percent_and_emulation_3_percent(full_campaign):
    _, rows = full_campaign
    idx = {(r["config"], r["mode"], r["controller"]): r for r in rows}
    short = []
    for (c, mode, ctrl), r in idx.items():
        ol = float(idx[(c, mode, "none")]["flutter_speed_m_s"])
        if ctrl in TARGET_LAWS and float(r["flutter_speed_m_s"]) < 1.2 * ol:
            short.append((c, mode, ctrl))  # a bracket top counts at its top, a lower bound under +20 % does not show it
        if ctrl == "none" and mode == "emulated" and abs(ol / float(idx[(c, "truth", "none")]["flutter_speed_m_s"]) - 1) > 0.03:
            short.append((c, mode, ctrl))
    assert not short, short
    assert {ctrl for _, _, ctrl in idx} >= set(TARGET_LAWS)
