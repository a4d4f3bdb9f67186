"""Selective mass scaling (the default, at 0.5 ms): the armature that lets the article step at
0.5 ms, and what it costs against the unscaled 0.25 ms comparison candidate."""

import numpy as np
import pytest

from rig.analysis.survey import survey
from rig.experiment import Rig
from rig.model import linear, mass_scaling, modal
from rig.model.build import STABLE_WH, StepStabilityError, build_article

SCALED_HALF_MS = {("simulation", "mass_scaling"): 1, ("simulation", "timestep"): 0.0005}
UNSCALED_QUARTER_MS = {("simulation", "mass_scaling"): 0, ("simulation", "timestep"): 0.00025}


@pytest.fixture(scope="module")
def scaled(prm, configs):
    return build_article(prm.replace(SCALED_HALF_MS), configs[0])


@pytest.fixture(scope="module")
def unscaled(prm, configs):
    return build_article(prm.replace(UNSCALED_QUARTER_MS), configs[0])


def test_the_default_is_mass_scaled_at_half_a_millisecond(prm):
    assert prm["simulation"]["mass_scaling"] == 1 and prm["simulation"]["timestep"] == pytest.approx(0.0005)


def test_a_half_millisecond_step_needs_it(prm, configs):
    with pytest.raises(StepStabilityError, match="stiffest mode"):
        build_article(prm.replace({("simulation", "mass_scaling"): 0, ("simulation", "timestep"): 0.0005}), configs[0])


def test_the_armature_sits_on_elastic_joints_and_meets_the_step_bound(scaled):
    m, q = scaled.model, scaled.qpos_eq
    loaded = np.flatnonzero(m.dof_armature > 0)
    assert len(loaded) > 0 and set(loaded) <= set(modal.elastic_dofs(m))
    f = modal.normal_modes(m, q).frequencies_hz
    assert 2 * np.pi * f[-1] * m.opt.timestep <= STABLE_WH
    A = linear.as_stepped_transition(m, q)
    assert np.max(np.abs(np.linalg.eigvals(A))) <= 1 + 1e-9


def test_the_table_modes_move_by_euler_s_own_error_only(unscaled, scaled):
    base = survey(unscaled)
    rows = survey(scaled)
    df = max(abs(r.frequency_hz / b.frequency_hz - 1) for r, b in zip(rows, base))
    dz = max(abs(r.damping_ratio / b.damping_ratio - 1) for r, b in zip(rows, base))
    assert df < 1e-3 and dz < 2e-3  # the modal dampers are tuned on the scaled model


def test_the_greedy_rule_keeps_the_low_modes(prm, configs):
    m0 = build_article(prm.replace(UNSCALED_QUARTER_MS), configs[0], damping=False)
    M = linear.mass_matrix(m0.model, m0.qpos_eq)
    K, _ = linear.stiffness_damping(m0.model, m0.qpos_eq)
    a = mass_scaling.selective_armature(M, K, modal.elastic_dofs(m0.model), 560.0)
    f0 = np.sqrt(np.abs(np.linalg.eigvals(np.linalg.solve(M, K)).real)) / (2 * np.pi)
    f1 = np.sqrt(np.abs(np.linalg.eigvals(np.linalg.solve(M + np.diag(a), K)).real)) / (2 * np.pi)
    f0, f1 = np.sort(f0), np.sort(f1)
    assert f0[-1] > 800 and f1[-1] <= 560
    low = (f0 > 1) & (f0 < 60)
    assert np.max(np.abs(f1[low] / f0[low] - 1)) < 1e-3
    with pytest.raises(mass_scaling.MassScalingError, match="above the kept band"):
        mass_scaling.selective_armature(M, K, modal.elastic_dofs(m0.model), 50.0)


def test_the_loop_keeps_the_hardware_delay_at_the_longer_step(scaled, unscaled):
    r = Rig(scaled)
    assert r.substeps == 4
    assert r.delay_s == pytest.approx(0.00025) and (r.delay_substeps, r.delay_fraction) == (0, pytest.approx(0.5))
    r0 = Rig(unscaled)
    assert r0.substeps == 8
    assert r0.delay_s == pytest.approx(0.00025) and (r0.delay_substeps, r0.delay_fraction) == (1, 0.0)
