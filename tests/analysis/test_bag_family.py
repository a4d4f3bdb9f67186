"""The sandbag family (rig.analysis.bag_family, issue 14): the bags' mass on the nominal article, modes re-solved."""

import numpy as np
import pytest

from rig.analysis import bag_family as bf, modal_model as mm, mode_uncertainty as mu, robustness, sampled_robustness as sr
from rig.controllers import suite
from rig.model import linear
from rig.model.reference import CONFIG_IDS


@pytest.fixture(scope="module")
def surveyed():
    return mu.survey()


@pytest.fixture(scope="module")
def families(surveyed):
    return bf.families(surveyed)


@pytest.fixture(scope="module")
def invsens(surveyed):
    return suite.design("InvSens", mm.fe_thesis_model(surveyed[0].article, surveyed[0].modes)).discrete()


def _radius(plant, dc):
    return robustness.largest_pole(np.linalg.eigvals(robustness.rig_loop_A(plant, dc)), dc.dt)


def test_bag_mass_matrix_is_mujocos_mass_matrix_difference(surveyed, families):
    """dM_c, from the bags' boxes alone, is what MuJoCo's own mass matrix of configuration 3 gains at q0,
    less the mass scaling's armature (a stepping device on the stiffest joints, chosen by the builder
    for each configuration, not part of the bags)."""
    q0 = surveyed[0].article.qpos_eq
    m3, m0 = surveyed[3].article.model, surveyed[0].article.model
    whole = linear.mass_matrix(m3, q0) - surveyed[0].modes.M - np.diag(m3.dof_armature - m0.dof_armature)
    dM = families[3].dM
    assert np.max(np.abs(dM - whole)) < 1e-9 * np.max(np.abs(dM))
    assert np.min(np.linalg.eigvalsh(dM)) > -1e-12 * np.max(np.abs(dM))  # a mass: never negative kinetic energy


def test_delta_max_is_the_configurations_largest_moment(surveyed, families):
    moments = {c: surveyed[c].moment_kg_m for c in CONFIG_IDS[1:]}
    assert set(families) == set(moments)
    for c, fam in families.items():
        assert fam.delta_max == pytest.approx(bf.max_moment() * max(moments.values()) / moments[c])
    assert min(f.delta_max for f in families.values()) == pytest.approx(bf.max_moment())  # the heaviest is swept to itself


def test_delta_zero_is_the_nominal_rig_model(surveyed, families):
    full0 = mm.rig_model(surveyed[0].article, surveyed[0].modes)
    p = families[3].member(0.0)
    assert p.names == full0.names
    np.testing.assert_allclose(p.frequencies_hz, full0.frequencies_hz, rtol=1e-12)
    # the damping: the structure's plus the modal dampers re-tuned by the builder's rule, as built
    assert np.max(np.abs(p.damping_matrix - full0.damping_matrix)) < 1e-4 * np.max(np.abs(full0.damping_matrix))
    np.testing.assert_allclose(np.abs(p.v_out), np.abs(full0.v_out), atol=1e-6 * np.max(np.abs(full0.v_out)))


@pytest.mark.parametrize("c", CONFIG_IDS[1:])
def test_delta_one_reproduces_the_configurations_own_linear_model(surveyed, families, c):
    """At delta = 1 the member is configuration c (held at the nominal equilibrium): its elastic
    modes below the sensor band within 0.5 % of the configuration's, the table modes the same ones."""
    own = mm.rig_model(surveyed[c].article, surveyed[c].modes)
    p = families[c].member(1.0)
    assert [n for n in p.names if not n.startswith("mode_")] == [n for n in own.names if not n.startswith("mode_")]
    band = [i for i, f in enumerate(own.frequencies_hz) if 2.0 < f < 50.0]
    err = np.asarray(p.frequencies_hz)[band] / np.asarray(own.frequencies_hz)[band] - 1
    assert np.max(np.abs(err)) < 0.005, (c, np.max(np.abs(err)))
    # not a trivial agreement: the bags move these modes by more than 5 % from the nominal's
    nominal = mm.rig_model(surveyed[0].article, surveyed[0].modes)
    assert np.max(np.abs(np.asarray(nominal.frequencies_hz)[band] / np.asarray(own.frequencies_hz)[band] - 1)) > 0.05


def test_invsens_configuration_3_spectral_radius_at_delta_one(surveyed, families, invsens):
    """The family reproduces the unstable sampled loop of InvSens in configuration 3 (the issue's case)."""
    rho_own, f_own = _radius(mm.rig_model(surveyed[3].article, surveyed[3].modes), invsens)
    rho, f = _radius(families[3].member(1.0), invsens)
    assert rho_own > 1 and rho > 1
    assert abs(rho - rho_own) < 1e-4 and abs(f - f_own) < 0.3
    assert _radius(families[3].member(0.0), invsens)[0] < 1  # nominal: stable


def test_sweep_finds_invsens_configuration_3_crossing(families, invsens):
    f = bf.stability_sweep(families[3], invsens)
    assert f.limit == sr.INSTABILITY and 0 < f.delta < 1
    assert 29 < f.frequency_hz < 33 and f.mode.startswith("out-of-table")
    assert _radius(families[3].member(f.delta - 2 * sr.TOL), invsens)[0] < 1
    assert _radius(families[3].member(f.delta + 2 * sr.TOL), invsens)[0] >= 1


def test_sweep_of_the_open_loop_ends_at_the_familys_limit(families):
    from rig.experiment import DiscreteController

    zero = DiscreteController(np.zeros((0, 0)), np.zeros((0, 4)), np.zeros((2, 0)), np.zeros((2, 4)), 0.002)
    f = bf.stability_sweep(families[3], zero)
    assert f.limit == sr.SWEEP_LIMIT and f.delta == pytest.approx(families[3].delta_max)
