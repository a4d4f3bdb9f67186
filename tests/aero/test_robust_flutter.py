"""The robust flutter margin (issue 17 item 4): closed forms and brute force on a 2-mode model,
the closed-loop path against python-control, and the article's margin against its configurations."""

import control
import numpy as np
import pytest

from rig.aero import robust_flutter as rf
from rig.aero.rfa import RogerRFA, p_sweep
from rig.aero.structure import ModalBasis

RHO = 1.225
SPEEDS = np.linspace(5.0, 150.0, 59)
NAMES = ("bending_1_sym", "torsion_1_sym")


def two_mode():
    """A bending-torsion pair with a coupled steady term: coalescence flutter near 77 m/s, 8.9 Hz."""
    w = 2 * np.pi * np.array([5.0, 12.0])
    A = np.zeros((4, 2, 2))
    A[0] = [[0, -0.5], [0.5, 0.3]]
    A[1] = [[-0.3, 0], [0, -0.1]]
    A[2] = [[-0.01, 0], [0, -0.005]]
    A[3] = [[-0.1, 0.05], [0.02, -0.05]]
    basis = ModalBasis(np.eye(2), w / (2 * np.pi), NAMES, np.eye(2), np.diag(0.04 * w), np.diag(w ** 2))
    return basis, RogerRFA(A, np.array([0.2]), 0.3, 0.0)


def test_nominal_matches_the_p_method_and_a_common_U_scales_the_speed_exactly():
    # The same U on every mode scales all frequencies by s = 1 + U delta; reduced-frequency
    # similarity then puts the flutter at s V_f0 exactly, so the worst case is (1 - |U|) V_f0 at delta = -sign(U).
    basis, rfa = two_mode()
    ref = p_sweep(basis, rfa, RHO, SPEEDS).first
    for u in (-0.2, 0.15):
        r = rf.robust_flutter_speed(basis, rfa, RHO, SPEEDS, {n: u for n in NAMES})
        assert r.nominal_speed == pytest.approx(ref.speed, abs=2e-3)
        assert r.nominal_frequency_hz == pytest.approx(ref.frequency_hz, rel=1e-3)
        assert r.robust_speed == pytest.approx((1 - abs(u)) * ref.speed, abs=3e-3)
        assert r.robust_frequency_hz == pytest.approx((1 - abs(u)) * ref.frequency_hz, rel=1e-3)
        assert r.delta == -np.sign(u) and r.bound == "exact" and r.robust_speed <= r.nominal_speed


def test_repeated_margin_matches_brute_force_gridding_and_mu_crosses_one_there():
    basis, rfa = two_mode()
    U = {"bending_1_sym": 0.1, "torsion_1_sym": -0.15}
    r = rf.robust_flutter_speed(basis, rfa, RHO, SPEEDS, U)
    # Brute force: the family built by hand, stability on a (delta, speed) grid, no bisection.
    w = 2 * np.pi * basis.frequencies_hz
    fine = np.arange(50.0, 110.0, 0.01)
    worst = np.inf
    for d in np.linspace(-1, 1, 41):
        s = np.array([1 + 0.1 * d, 1 - 0.15 * d])
        b = ModalBasis(basis.shapes, basis.frequencies_hz * s, NAMES, basis.M, np.diag(0.04 * w * s), np.diag((w * s) ** 2))
        first = next(V for V in fine if np.linalg.eigvals(rfa.state_matrix(b, RHO, V)).real.max() >= 0)
        worst = min(worst, first)
    assert r.robust_speed == pytest.approx(worst, abs=0.02)
    assert r.robust_speed < r.nominal_speed - 1.0
    pb = rf.Problem(basis, rfa, RHO, SPEEDS, U)
    assert abs(pb.delta_margin(r.robust_speed - 0.05)) > 1.0  # mu < 1 just below
    assert abs(pb.delta_margin(r.robust_speed + 0.05)) <= 1.0  # mu >= 1 just above
    ind = rf.robust_flutter_speed(basis, rfa, RHO, SPEEDS, U, structure="independent")
    assert ind.bound == "upper" and ind.robust_speed <= r.robust_speed + 1e-3 and len(ind.delta) == 2


def test_bad_inputs_are_refused_by_name():
    basis, rfa = two_mode()
    with pytest.raises(rf.RobustFlutterError, match="density"):
        rf.robust_flutter_speed(basis, rfa, -1.0, SPEEDS, {"torsion_1_sym": -0.1})
    with pytest.raises(rf.RobustFlutterError, match="increasing"):
        rf.robust_flutter_speed(basis, rfa, RHO, SPEEDS[::-1], {"torsion_1_sym": -0.1})
    with pytest.raises(rf.RobustFlutterError, match="none of the uncertain modes"):
        rf.robust_flutter_speed(basis, rfa, RHO, SPEEDS, {"bending_2_sym": -0.1})
    with pytest.raises(rf.RobustFlutterError, match="lowest speed"):
        rf.robust_flutter_speed(basis, rfa, RHO, np.linspace(90, 150, 5), {"torsion_1_sym": -0.1})
    ch = rf.Channels(np.ones((2, 2)), np.ones((4, 2)))
    with pytest.raises(rf.RobustFlutterError, match="4 accelerometers"):
        rf.robust_flutter_speed(basis, rfa, RHO, SPEEDS, {"torsion_1_sym": -0.1}, control.ss([], [], [], np.zeros((2, 2))), channels=ch)


def synthetic_channels():
    return rf.Channels(np.array([[0.8, 0.3], [0.4, -0.6]]), np.array([[30.0, 10.0], [25.0, -20.0], [30.0, 12.0], [20.0, 25.0]]))


def test_closed_loop_poles_match_python_control_feedback():
    basis, rfa = two_mode()
    ch = synthetic_channels()
    K = control.ss([[-20.0]], [[0.01, -0.02, 0.0, 0.03]], [[1.0], [-0.5]], 1e-4 * np.arange(8.0).reshape(2, 4))
    A, B, C, D = rf.plant(basis, rfa, RHO, 60.0, ch)
    ref = control.feedback(control.ss(A, B, C, D), K, sign=1).poles()
    got = rf.closed_loop_poles(basis, rfa, RHO, 60.0, ch, K)
    assert np.allclose(np.sort_complex(got), np.sort_complex(ref), atol=1e-8)
    zero = control.ss([], [], [], np.zeros((2, 4)))
    open_ = np.sort_complex(np.linalg.eigvals(rfa.state_matrix(basis, RHO, 60.0)))
    assert np.allclose(np.sort_complex(rf.closed_loop_poles(basis, rfa, RHO, 60.0, ch, zero)), open_)
    held = rf.closed_loop_poles(basis, rfa, RHO, 60.0, ch, control.ss([], [], [], np.zeros((2, 4)), dt=0.002))
    assert np.allclose(np.sort_complex(held[np.isfinite(held.real) & (held.real > -1e4)]), open_, atol=1e-6)


def velocity_feedback(gain: float, dt: float = 0.0):
    """Each aileron stinger pushes against the trailing-edge velocity on its wing (accelerometers 2
    and 4: a leaky integral of the acceleration, corner 0.5 Hz): N per in/s."""
    a = 2 * np.pi * 0.5
    K = control.ss(-a * np.eye(2), np.array([[0, 1.0, 0, 0], [0, 0, 0, 1.0]]), -gain * np.eye(2), np.zeros((2, 4)))
    return K if dt == 0 else control.c2d(K, dt, "tustin")


@pytest.fixture(scope="module")
def article_family(prm, nominal):
    from rig.aero import ironbird

    aero = ironbird.aero_parameters(prm.source)
    setup = ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], [10.0, 20.0])
    basis, _, rfa = setup.aeroelastic(nominal)
    return basis, rfa, rf.channels(nominal, basis), aero


def test_article_margin_open_and_closed_loop(article_family):
    from rig.analysis import lft

    basis, rfa, ch, aero = article_family
    speeds = np.linspace(40.0, 100.0, 25)
    U = lft.measured_U()
    ol = rf.robust_flutter_speed(basis, rfa, aero["density"], speeds, U, band_hz=rf.WING_BAND_HZ, n_delta=5)
    assert set(ol.modes) == set(U) and ol.robust_speed < ol.nominal_speed
    assert ol.nominal_speed == pytest.approx(p_sweep(basis, rfa, aero["density"], speeds).first_of("flutter").speed, abs=0.01)
    cont = rf.robust_flutter_speed(basis, rfa, aero["density"], speeds, U, velocity_feedback(0.5), channels=ch,
                                   band_hz=rf.WING_BAND_HZ, n_delta=5)
    disc = rf.robust_flutter_speed(basis, rfa, aero["density"], speeds, U, velocity_feedback(0.5, 0.002), channels=ch,
                                   band_hz=rf.WING_BAND_HZ, n_delta=5)
    assert cont.closed_loop and abs(cont.nominal_speed - ol.nominal_speed) > 0.5  # the loop acts
    assert disc.nominal_speed == pytest.approx(cont.nominal_speed, rel=0.01)  # 500 Hz against continuous
    assert disc.robust_speed == pytest.approx(cont.robust_speed, rel=0.01)
    assert cont.robust_speed <= cont.nominal_speed
