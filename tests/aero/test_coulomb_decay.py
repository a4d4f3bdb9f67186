"""The free-decay fit with the bearings' Coulomb friction (rig.aero.coulomb_decay) on a synthetic decay."""

import numpy as np
import pytest

from rig.aero import coulomb_decay as cd

RATE = 500.0
W = 2 * np.pi * np.array([0.69, 0.88])  # rad/s: a lightly damped root beside a heavily damped one
ZETA = np.array([0.02, 0.10])
MASS = np.array([200.0, 300.0])  # kg, modal
PHI = np.array([[1.0, 0.6, -0.8, 0.3], [0.5, -1.0, 0.7, 0.9]]).T  # (4 armatures, 2 modes), m per unit
FRICTION = np.array([0.0050, 0.0055, 0.0045, 0.0050])  # N per bearing


def decay(friction, seconds=22.0, substeps=8, kick=None):
    """Armature positions (n, 4), m, in 1 um counts, of the two modes' free decay from a velocity
    ``kick`` (2,) m/s (default 1.5 and 1.0 mm times each mode's frequency), each bearing's force
    -F tanh(v / 5e-5 m/s) (the twin's frictionloss law), integrated semi-implicitly at RATE x substeps."""
    h = 1 / (RATE * substeps)
    q, v = np.zeros(2), (np.array([1.5e-3, 1.0e-3]) * W if kick is None else np.asarray(kick, float))
    out = np.empty((int(seconds * RATE), 4))
    for i in range(len(out)):
        out[i] = PHI @ q
        for _ in range(substeps):
            f = -friction * np.tanh(PHI @ v / 5e-5)
            v = v + h * (-2 * ZETA * W * v - W ** 2 * q + PHI.T @ f / MASS)
            q = q + h * v
    return np.round(out / 1e-6) * 1e-6


def state_space():
    """(A, B) of the two modes with the four armature forces as inputs."""
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.diag(W ** 2), -np.diag(2 * ZETA * W)]])
    B = np.vstack([np.zeros((2, 4)), (PHI / MASS).T])
    return A, B


def excursions(forces):
    """The model's armature excursions (n, 4), m, for the bearings' forces (n, 4), N, held over each
    sample from rest (the exact discretisation, as ``burst_level.Predictor.excursions``)."""
    import scipy.linalg as sla

    A, B = state_space()
    big = sla.expm(np.block([[A, B], [np.zeros((4, 8))]]) / RATE)
    Ad, Bd = big[:4, :4], big[:4, 4:]
    x, out = np.zeros(4), np.empty((len(forces), 4))
    for i, f in enumerate(forces):
        out[i] = PHI @ x[:2]
        x = Ad @ x + Bd @ f
    return out


def roots():
    return W * (-ZETA + 1j * np.sqrt(1 - ZETA ** 2))


def zeta(p):
    return -p.real / abs(p)


@pytest.fixture(scope="module")
def records():
    return decay(FRICTION), decay(0 * FRICTION)


def test_the_linear_root_and_the_frictions_size_are_recovered_beside_the_bearings_friction(records):
    """With the friction (four bearings, 4.5-5.5 mN), the fit that models it gives the lightly
    damped root's damping ratio within 3 % and its frequency within 0.1 %, and the friction's
    size within 10 % of the bearings' mean, where the same fit without it is 10 % high; without
    the friction in the record the size comes out zero (at its bound) and the root within 0.5 %
    and 0.02 %. Started 5 % off in frequency and damping."""
    with_friction, without = records
    p1, p2 = roots()
    start = int(RATE)  # the rig's fits start 1 s after the burst, with the record before it
    guess = [complex(1.05 * p1.real, 0.95 * p1.imag), complex(0.95 * p2.real, 1.05 * p2.imag)]
    f_hz = W[0] / (2 * np.pi)
    got = cd.identify_roots(with_friction, RATE, start, len(with_friction), f_hz, guess, excursions=excursions)
    linear = cd.identify_roots(with_friction, RATE, start, len(with_friction), f_hz, guess)
    assert zeta(got.roots[0]) == pytest.approx(ZETA[0], rel=0.03)
    assert got.roots[0].imag == pytest.approx(p1.imag, rel=1e-3)
    assert got.friction_n == pytest.approx(FRICTION.mean(), rel=0.1)
    assert linear.friction_n is None and zeta(linear.roots[0]) > 1.1 * ZETA[0]  # the friction's share taken for damping
    clean = cd.identify_roots(without, RATE, start, len(without), f_hz, guess, excursions=excursions)
    assert clean.friction_n == 0.0
    assert zeta(clean.roots[0]) == pytest.approx(ZETA[0], rel=0.005)
    assert clean.roots[0].imag == pytest.approx(p1.imag, rel=2e-4)


def test_a_short_heavily_damped_window_holds_the_frictions_size_from_the_long_decay(records):
    """The flutter margin's partner case: a window of five time constants of the heavily damped
    root (0.88 Hz at 0.10), kicked mostly in that root (0.5 mm: the friction's forced response 7 %
    of the window's peak; 3-5 % in the twin's partner windows), beside the lightly damped one held
    at its pole from the long decay. The linear fit takes the friction's work for damping (+7.5 %
    here); holding the friction's size identified on the long decay puts the root within 0.05 %
    in frequency and 1 % in damping ratio; on the record without friction the held size (zero)
    leaves the fit as good."""
    with_friction, without = records
    p1, p2 = roots()
    f_hz = W[0] / (2 * np.pi)
    start = int(RATE)
    long = cd.identify_roots(with_friction, RATE, start, len(with_friction), f_hz, [p1, p2], excursions=excursions)
    seconds = 5 / (ZETA[1] * W[1])
    kick = np.array([0.15, 1.0]) * 0.5e-3 * W
    short, short_clean = decay(FRICTION, seconds, kick=kick), decay(0 * FRICTION, seconds, kick=kick)
    guess = complex(0.95 * p2.real, 1.03 * p2.imag)
    f2 = W[1] / (2 * np.pi)
    a = int(0.2 * RATE)
    linear = cd.identify_roots(short, RATE, a, len(short), f2, [guess], [long.roots[0]]).roots[0]
    held = cd.identify_roots(short, RATE, a, len(short), f2, [guess], [long.roots[0]], excursions, long.friction_n).roots[0]
    assert zeta(linear) > 1.05 * ZETA[1]
    assert held.imag == pytest.approx(p2.imag, rel=5e-4)
    assert zeta(held) == pytest.approx(ZETA[1], rel=0.01)
    clean = cd.identify_roots(without, RATE, start, len(without), f_hz, [p1, p2], excursions=excursions)
    same = cd.identify_roots(short_clean, RATE, a, len(short), f2, [guess], [clean.roots[0]], excursions, clean.friction_n).roots[0]
    assert zeta(same) == pytest.approx(ZETA[1], rel=0.01) and same.imag == pytest.approx(p2.imag, rel=1e-3)


def test_friction_signs_oppose_the_velocity_and_the_response_starts_from_rest():
    """``friction_signs`` opposes the velocity; ``friction_response`` is zero up to its start and
    the model's response to the signs from rest there."""
    t = np.arange(2000) / RATE
    x = 1e-3 * np.sin(2 * np.pi * 0.7 * t)[:, None]
    u = cd.friction_signs(x, RATE, 2.0)
    v = np.cos(2 * np.pi * 0.7 * t)
    core = slice(100, -100)
    assert np.all(np.sign(u[core, 0][np.abs(v[core]) > 0.1]) == -np.sign(v[core][np.abs(v[core]) > 0.1]))
    enc = np.tile(x, (1, 4)) * np.array([1.0, -0.5, 0.8, 0.3])
    r = cd.friction_response(enc, RATE, 300, 2.0, excursions)
    assert np.all(r[:300] == 0)
    assert r[300:] == pytest.approx(excursions(cd.friction_signs(enc, RATE, 2.0)[300:]), abs=1e-15)
