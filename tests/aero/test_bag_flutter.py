"""The bags' matrix family of the robust flutter margin (rig.aero.bag_flutter): the thesis's OLS on
each matrix entry, the family's members and search, and on the article the representation that
puts a configuration's own matrices on the nominal flutter modes."""

import numpy as np
import pytest

from rig.aero import bag_flutter as bfl, robust_flutter as rf
from rig.aero.structure import ModalBasis

from test_robust_flutter import RHO, SPEEDS, two_mode


def test_thesis_slopes_are_each_entrys_ols_against_tau_times_tau_max():
    rng = np.random.default_rng(3)
    moments = {0: 0.0, 1: 0.8, 2: 1.9, 3: 2.5, 4: 1.1}
    true = rng.normal(size=(2, 3, 3))
    mats = {c: tau * true + 0.01 * rng.normal(size=true.shape) for c, tau in moments.items()}
    slope, r2 = bfl.thesis_slopes(moments, mats)
    cs = sorted(moments)
    for idx in [(0, 0, 0), (1, 2, 1), (0, 1, 2)]:
        b, a = np.polyfit([moments[c] for c in cs], [mats[c][idx] for c in cs], 1)
        assert slope[idx] == pytest.approx(b * 2.5, rel=1e-9)
    assert np.all(r2 > 0.99)
    with pytest.raises(bfl.BagFlutterError, match="at least 3 configurations"):
        bfl.thesis_slopes({0: 0.0, 1: 1.0}, {0: true, 1: true})


def test_members_span_delta_in_0_1_and_a_mass_matrix_that_is_not_positive_is_refused():
    basis, _ = two_mode()
    dX = np.zeros((2, 3, 2, 2))
    dX[0, 0] = [[0.2, 0.05], [0.05, 0.1]]
    dX[1, 2] = np.diag([30.0, -50.0])
    fam = bfl.MatrixFamily(basis, dX, ("a", "b"), np.ones_like(dX))
    assert fam.bounds == (0.0, 1.0) and fam.modes == ("a", "b")
    m0 = fam.member(0.0)
    assert np.allclose(m0.M, basis.M) and np.allclose(m0.K, basis.K) and np.allclose(m0.frequencies_hz, basis.frequencies_hz)
    both = fam.member(1.0)
    assert np.allclose(both.M, basis.M + dX[0, 0]) and np.allclose(both.K, basis.K + dX[1, 2])
    assert np.allclose(fam.member((1.0, 0.0)).K, basis.K)  # the channels move one at a time
    bad = bfl.MatrixFamily(basis, -2 * dX[:1] / 0.2, ("a",), np.ones_like(dX[:1]))
    assert not bad.feasible(1.0) and bad.cap(1.5) < 0.5
    with pytest.raises(bfl.BagFlutterError, match="not positive definite"):
        bad.member(1.0)


def test_worst_case_over_a_mass_family_matches_brute_force_and_independent_reaches_lower():
    """Two bags: one adds torsional inertia and a bending-torsion coupling (its torsion frequency
    falls towards bending's: the flutter speed falls), the other adds bending mass (the flutter
    speed rises); the repeated margin is the minimum over a fine delta grid, the independent one
    (the first bag alone) below it."""
    basis, rfa = two_mode()
    dX = np.zeros((2, 3, 2, 2))
    dX[0, 0] = [[0.0, 0.08], [0.08, 0.3]]
    dX[1, 0] = [[0.1, -0.02], [-0.02, 0.0]]
    fam = bfl.MatrixFamily(basis, dX, ("aft", "fore"), np.ones_like(dX))
    pb = rf.Problem(basis, rfa, RHO, SPEEDS, fam)
    brute = min(pb.flutter_speed(d)[0] for d in np.linspace(0, 1, 41))
    rep = rf.robust_flutter_speed(basis, rfa, RHO, SPEEDS, fam)
    assert rep.modes == ("aft", "fore") and 0 <= rep.delta <= 1
    assert rep.robust_speed == pytest.approx(brute, abs=0.02) and rep.robust_speed < rep.nominal_speed
    ind = rf.robust_flutter_speed(basis, rfa, RHO, SPEEDS, fam, structure="independent")
    assert all(0 <= d <= 1 for d in ind.delta) and ind.robust_speed < rep.robust_speed - 0.5
    corners = {d: pb.flutter_speed(d)[0] for d in [(0, 0), (0, 1), (1, 0), (1, 1)]}
    assert ind.robust_speed <= min(corners.values()) + 1e-3 and ind.delta == (1.0, 0.0)
    (v, mu, d), = rf.mu_curve(basis, rfa, RHO, SPEEDS, fam, [rep.robust_speed - 0.5])
    assert d > 0 and mu < 1  # below the margin no admissible delta destabilises; only the positive side is searched


@pytest.fixture(scope="module")
def article_family(prm):
    from rig.aero import ironbird
    from rig.analysis import mode_uncertainty as mu

    surveyed = mu.survey()
    aero = ironbird.aero_parameters(prm.source)
    speeds = np.linspace(aero["speed_min"], aero["speed_max"], int(aero["speed_count"]))
    setup = ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], speeds)
    basis, _, fit = setup.aeroelastic(surveyed[0].article)
    return surveyed, setup, basis, fit


def _flutter(basis, fit, setup, band):
    return rf.Problem(basis, fit, setup.density, setup.speeds, {basis.names[0]: 0.0}, band_hz=band).flutter_speed(0.0)[0]


def test_a_configurations_own_matrices_on_the_nominal_modes_reproduce_its_flutter(article_family):
    """Configuration 3 (the largest moment, the lowest flutter): its own linear model's M, C, K on
    configuration 0's flutter modes with configuration 0's aerodynamics flutters where its own
    p-method does (pendulum and wing); the bags' mass alone, held at the nominal equilibrium
    (rig.analysis.bag_family's dM and the weight's dK, no load stiffening), misses the pendulum."""
    from rig.analysis import bag_family as bf

    surveyed, setup, b0, fit0 = article_family
    b3, _, fit3 = setup.aeroelastic(surveyed[3].article)
    exact = bfl.on_nominal_modes(b0, surveyed[3].modes, surveyed[0].modes)
    for band, tol in ((None, 0.001), (rf.WING_BAND_HZ, 0.005)):
        assert _flutter(exact, fit0, setup, band) == pytest.approx(_flutter(b3, fit3, setup, band), rel=tol)
    a3, q0, P = surveyed[3].article, surveyed[0].article.qpos_eq, b0.shapes
    held = ModalBasis(P, b0.frequencies_hz, b0.names, b0.M + P.T @ bf.bag_mass_matrix(a3, q0) @ P,
                      b0.C + (exact.C - b0.C), b0.K + P.T @ bf.bag_weight_stiffness(a3, q0) @ P)
    assert _flutter(held, fit0, setup, None) > 1.01 * _flutter(b3, fit3, setup, None)


def test_the_bag_family_on_the_article(article_family, prm):
    """Two channels (the wings), whose matrices add up to each configuration's own; at delta = 1 the
    fore-aft gravity pendulum keeps its frequency (the bags' mass and their weight's load
    stiffening cancel) while the table modes fall."""
    surveyed, _, b0, _ = article_family
    fam = bfl.bag_family(surveyed, b0, prm)
    assert fam.channels == ("left_bags", "right_bags") and fam.bounds == (0.0, 1.0)
    wings = bfl.wing_matrices({c: surveyed[c] for c in (0, 3)}, b0, prm)[3]
    whole = bfl.projected(b0, surveyed[3].modes, surveyed[0].modes)
    for x, tol in ((0, 1e-3), (2, 0.01)):  # M, K (the modal dampers are re-tuned per article: C does not add)
        assert np.abs(wings[:, x].sum(axis=0) - whole[x]).max() < tol * np.abs(whole[x]).max()
    rows = {r[0]: r for r in bfl.table_rows(fam)}
    assert abs(rows["suspension_x"][2]) < 0.005
    assert all(rows[n][2] < 0 for n in ("bending_1_sym", "torsion_1_sym", "bending_2_asym"))
