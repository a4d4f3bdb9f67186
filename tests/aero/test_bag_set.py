"""The robust flutter margin over the set of sandbag loadings (rig.aero.bag_set): the set is the
Monte Carlo's, its members are the configurations' representation, the search finds the worst."""

import math

import numpy as np
import pytest

from rig.aero import bag_set as bs, robust_flutter as rf
from rig.model import configurations as cf


def test_search_finds_a_vertex_minimum_and_an_interior_one_and_is_deterministic():
    corner = lambda u: float(np.sum((u - np.array([1.0, 0.0, 1.0])) ** 2))  # noqa: E731
    u, v, first = bs.search(corner, 3, n_random=4, starts=1)
    assert np.array_equal(u, [1.0, 0.0, 1.0]) and v == 0.0 and len(first) == 8 + 1 + 4
    target = np.array([0.3, 0.62, 0.81, 0.05])
    inner = lambda u: float(np.sum(np.abs(u - target)))  # noqa: E731
    u, v, _ = bs.search(inner, 4, seed=5, min_step=1 / 64, tol=0.0, max_calls=500)
    assert np.abs(u - target).max() <= 1 / 64 and v < 4 / 64
    assert np.array_equal(bs.search(inner, 4, seed=5)[0], bs.search(inner, 4, seed=5)[0])
    # Two local minima: the compass search from the best two first-stage points keeps the lower.
    two = lambda u: min(float(np.sum((u - 0.2) ** 2)) + 0.5, float(np.sum((u - 0.8) ** 2)))  # noqa: E731
    assert bs.search(two, 2, n_random=0)[1] == pytest.approx(0.0, abs=1e-3)
    with pytest.raises(bs.BagSetError, match="starts 0"):
        bs.search(corner, 3, starts=0)


@pytest.fixture(scope="module")
def bag_set(prm, configs):
    return bs.BagSet(cf.sandbag_ranges(configs), prm)


def test_the_set_is_the_monte_carlos_every_draw_and_configuration_a_member(bag_set, prm, configs):
    """Every draw of the sampler and every configuration is the member at its own coordinates; every
    member is a valid loading (its footprint on the wing) within the ranges."""
    r = bag_set.ranges

    def coords(config):
        bags = {b.wing: b for b in config.sandbags}
        return np.array([(getattr(bags[w], q) - r[q][0]) / (r[q][1] - r[q][0]) for w in cf.WINGS for q in bs.QUANTITIES])

    for config in list(cf.random_configurations(configs, prm, 30, 4)) + [configs[c] for c in range(1, 7)]:
        if len(config.sandbags) == 2:
            assert bs.key(bag_set.configuration(coords(config))) == bs.key(config)
    for u in np.random.default_rng(1).random((200, 6)) ** 0.3:  # crowd the heavy, aft, outboard corner
        member = bag_set.configuration(u)
        cf.validate(member, prm)
        for b in member.sandbags:
            assert all(r[q][0] - 1e-9 <= getattr(b, q) <= r[q][1] + 1e-9 for q in bs.QUANTITIES)
    assert bag_set.configuration(np.zeros(6)).sandbags == ()  # the bare article
    heavy_fore = bag_set.configuration(np.array([1, 0, 0, 1, 1, 1.0])).sandbags
    assert heavy_fore[0].chord_fraction > r["chord_fraction"][0]  # the heaviest bag's footprint keeps it off the leading edge
    assert heavy_fore[1].chord_fraction == r["chord_fraction"][1] and heavy_fore[1].mass == r["mass"][1]
    twin = bs.BagSet(r, prm, "repeated").configuration(np.array([0.5, 0.2, 0.9]))
    assert [(b.mass, b.span, b.chord_fraction) for b in twin.sandbags][0] == [(b.mass, b.span, b.chord_fraction) for b in twin.sandbags][1]
    with pytest.raises(bs.BagSetError, match="structure 'both'"):
        bs.BagSet(r, prm, "both")
    with pytest.raises(bs.BagSetError, match="need 6 finite"):
        bag_set.configuration(np.array([0.5, math.nan, 0, 0, 0, 0]))


@pytest.fixture(scope="module")
def members(prm, configs):
    import rig
    from rig.aero import ironbird

    aero = ironbird.aero_parameters(prm.source)
    speeds = np.linspace(aero["speed_min"], aero["speed_max"], int(aero["speed_count"]))
    setup = ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], speeds)
    a0 = rig.build_article(prm, configs[0])
    basis, _, fit = setup.aeroelastic(a0)
    return bs.Members(basis, rig.normal_modes(a0.model, a0.qpos_eq), fit, setup.density, speeds, prm)


def test_a_coarse_search_on_the_article_returns_the_lowest_member_it_saw(members, prm, configs):
    """The repeated set on a coarse search (the vertices, the centre, one compass pass at half the box):
    the answer is a member, no first-stage member flutters lower, and it is what the member's own
    matrices on the nominal modes give (the bag_flutter representation of a configuration)."""
    from rig.aero import bag_flutter

    rep = bs.BagSet(cf.sandbag_ranges(configs), prm, "repeated")
    r = bs.worst_case(members, rep, None, n_random=0, step=0.5, min_step=0.5, starts=1)
    assert r.bound == "upper" and r.modes == bs.NAMES and len(r.delta) == 6 and r.member is not None
    assert r.robust_speed < r.nominal_speed and r.robust_speed <= min(v for _, v in r.samples) + 1e-9
    assert len(r.member.sandbags) == 2 and r.delta[0] == r.delta[3] > 0
    import rig

    a = rig.build_article(prm, r.member)
    own = bag_flutter.on_nominal_modes(members.basis, rig.normal_modes(a.model, a.qpos_eq), members.nominal_modes)
    again = rf.Problem(own, members.rfa, members.density, members.speeds, {own.names[0]: 0.0}).flutter_speed(0.0)[0]
    assert again == r.robust_speed
    assert members.flutter(cf.Configuration(0, "bare"), None)[0] == r.nominal_speed  # the empty member is the nominal


@pytest.mark.slow
def test_the_repeated_sets_worst_case_is_at_or_below_a_grid_over_the_set(members, prm, configs):
    """Brute force on a 4 x 4 x 4 grid of the repeated set (64 members): none flutters below the
    search's worst case, for either instability."""
    rep = bs.BagSet(cf.sandbag_ranges(configs), prm, "repeated")
    grid = np.array(np.meshgrid(*[np.linspace(0, 1, 4)] * 3, indexing="ij")).reshape(3, -1).T
    for band in (None, rf.WING_BAND_HZ):
        r = bs.worst_case(members, rep, band)
        brute = min(members.flutter(rep.configuration(u), band)[0] for u in grid)
        assert r.robust_speed <= brute + 1e-3, (band, r.robust_speed, brute)
