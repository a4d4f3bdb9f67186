"""The article model: loads from the committed MJCF, hangs statically, suspension at 1.1 Hz or below, every mode damped."""

import mujoco
import numpy as np
import pytest

from rig.model import modal
from rig.model.article import ACCELEROMETERS, STINGERS
from rig.model.build import build_article
from rig.model.reference import MODE_NAMES
from rig.paths import MODEL_DIR


def test_committed_mjcf_loads_and_matches_the_builder(nominal):
    model = mujoco.MjModel.from_xml_path(str(MODEL_DIR / "scene.xml"))
    assert model.nbody == nominal.model.nbody and model.njnt == nominal.model.njnt
    assert model.ntendon == nominal.model.ntendon and model.nsensor == nominal.model.nsensor
    # Same masses: the committed copy is the calibrated nominal article (STL stores float32
    # vertices, so mesh masses agree to about 1e-6).
    np.testing.assert_allclose(model.body_mass, nominal.model.body_mass, rtol=1e-5)
    assert model.nkey == 1 and model.key("equilibrium").qpos.shape == (model.nq,)


def test_instrumentation_present(nominal):
    m = nominal.model
    for a in ACCELEROMETERS:
        assert m.sensor(a).type == mujoco.mjtSensor.mjSENS_ACCELEROMETER
    for s in STINGERS:
        assert m.joint(f"{s}_armature").type == mujoco.mjtJoint.mjJNT_SLIDE
        assert m.sensor(f"force_{s}").type == mujoco.mjtSensor.mjSENS_ACTUATORFRC


def test_equilibrium_is_static(nominal):
    m = nominal.model
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key("equilibrium").id)
    for _ in range(2000):  # one second
        mujoco.mj_step(m, d)
    assert np.max(np.abs(d.qvel)) < 1e-6
    assert np.max(np.abs(d.qpos - nominal.qpos_eq)) < 1e-7
    # At rest each accelerometer feels +1 g along the wing normal, the stinger holds its armature.
    np.testing.assert_allclose([d.sensor(a).data[2] for a in ACCELEROMETERS], 9.81, rtol=1e-3)
    for s in STINGERS:
        assert abs(d.qpos[m.joint(f"{s}_armature").qposadr[0]]) < 1e-6  # mid-stroke
        assert d.sensor(f"force_{s}").data[0] == pytest.approx(-nominal.params["stinger"]["armature_mass"] * 9.81, rel=1e-3)


RIGID_BODY_MAX_HZ = 1.1  # Callahan 2019: the suspension modes lie "at around 1 Hz or below"
MIN_DAMPING_RATIO = 0.0005  # every mode of the suspended article has some damping


def _as_stepped_modes(model: mujoco.MjModel, qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(frequencies in Hz, damping ratios) of every oscillatory pole of the model as stepped."""
    d = mujoco.MjData(model)
    d.qpos[:] = qpos
    mujoco.mj_forward(model, d)
    A = np.zeros((2 * model.nv + model.na,) * 2)
    mujoco.mjd_transitionFD(model, d, 1e-6, True, A, None, None, None)
    lam = np.log(np.linalg.eigvals(A).astype(complex)) / model.opt.timestep
    osc = lam[lam.imag > 1e-6]
    o = np.argsort(np.abs(osc))
    return np.abs(osc[o]) / (2 * np.pi), -osc[o].real / np.abs(osc[o])


@pytest.mark.parametrize("cid", range(7))
def test_rigid_body_modes_at_1p1_hz_or_below(prm, configs, cid):
    from rig.model.build import build_article

    article = build_article(prm, configs[cid])
    modes = modal.normal_modes(article.model, article.qpos_eq)
    rigid = modes.frequencies_hz[:6]
    assert np.all(rigid <= RIGID_BODY_MAX_HZ), rigid
    assert modes.frequencies_hz[6] > 3.0  # the first elastic mode is well clear


def test_every_mode_of_the_exported_mjcf_is_damped(nominal):
    # Plain MuJoCo on the committed scene, linearised as stepped: no mode without damping
    # (the yaw pendulum had none before the feet were damped sideways), none above 1.1 Hz
    # among the six suspension modes.
    model = mujoco.MjModel.from_xml_path(str(MODEL_DIR / "scene.xml"))
    f, zeta = _as_stepped_modes(model, model.key("equilibrium").qpos)
    assert len(f) == model.nv  # every mode oscillates: no free drift, no overdamped pair
    assert zeta.min() >= MIN_DAMPING_RATIO, (f[np.argmin(zeta)], zeta.min())
    assert np.all(f[:6] <= RIGID_BODY_MAX_HZ) and f[6] > 3.0, f[:7]


def test_too_long_a_step_is_refused_before_simulating(prm, configs):
    from rig.model.build import StepStabilityError, build_article

    # Without mass scaling (which would add armature until the step is stable), 1 ms is refused.
    with pytest.raises(StepStabilityError, match=r"physics step 0.001 s is too long"):
        build_article(prm.replace({("simulation", "timestep"): 0.001, ("simulation", "mass_scaling"): 0}), configs[0])


def test_modal_dampers_are_sparse_explicitly_stable_and_on_target(nominal, prm, configs):
    # The integrator applies the dampers' damping explicitly: their coefficients are thinned for
    # speed, and a step long enough to make that damping unstable is refused.
    from rig.model.build import DAMPER_COEF_FLOOR, StepStabilityError, add_modal_dampers, build_article
    from rig.model.reference import damping_ratios
    from rig.analysis.survey import survey

    m = nominal.model
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER
    dampers = [i for i in range(m.ntendon) if m.tendon(i).name.startswith("modal_damper_")]
    assert len(dampers) == 6
    for i in dampers:
        coef = np.abs(m.wrap_prm[m.tendon_adr[i]:m.tendon_adr[i] + m.tendon_num[i]])
        assert coef.min() >= DAMPER_COEF_FLOOR * coef.max() and m.tendon_num[i] < m.njnt
    np.testing.assert_allclose([r.damping_ratio for r in survey(nominal)], damping_ratios(), rtol=2e-3)
    bare = build_article(prm, configs[0], damping=False)
    modes = modal.normal_modes(bare.model, bare.qpos_eq)
    with pytest.raises(StepStabilityError, match="modal dampers' explicit damping"):
        add_modal_dampers(bare.spec, bare.model, modes, damping_ratios(), timestep=0.05)


def test_a_one_sided_article_still_has_its_six_table_modes(prm, configs):
    # Monte Carlo draw 15 (seed 0): 4.9 lb far aft on the left wing, 1.3 lb on the right. Its second
    # bending pair localises on one wing each and both read as symmetric; the pair's second mode
    # takes the antisymmetric name, so the article builds (its modal dampers need all six).
    from rig.model.configurations import random_configurations
    from rig.model.modal import normal_modes

    draw = random_configurations(configs, prm, 20, 0)[15]
    article = build_article(prm, draw)
    modes = normal_modes(article.model, article.qpos_eq)
    f = {n: modes.frequencies_hz[i] for n, i in modes.table.items()}
    assert sorted(f) == sorted(MODE_NAMES) and len(set(modes.table.values())) == 6
    assert f["bending_1_sym"] < f["bending_1_asym"] < f["bending_2_sym"] < f["bending_2_asym"]
