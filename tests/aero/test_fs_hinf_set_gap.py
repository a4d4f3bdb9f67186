"""The two options docs/fs_hinf_set_gap.py uses: a sampled plant with every stinger commanded (a
rig record's replay) and configuration models on a wider modal basis (the truncation check)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rig.aero import suppression as S


def test_a_plant_with_every_stinger_commanded_is_the_aileron_loop_plus_the_gust_lines(emulation_model):
    from rig.analysis.robustness import AMPLIFIER_BANDWIDTH_HZ, amplifier_blend
    from rig.experiment import demo_velocity_feedback
    from rig.hardware.accelerometers import BANDWIDTH_HZ

    em, aero = emulation_model
    rho, U = aero["density"], 28.0
    ctrl = demo_velocity_feedback()
    p2, p4 = S.sampled_plant(em, U, rho), S.sampled_plant(em, U, rho, inputs=range(4))
    assert p4.B.shape[1] == 4 and p4.A.shape[0] == p2.A.shape[0] + 4

    def closed(p, cols):
        B = p.B[:, cols]
        return np.linalg.eigvals(np.block([[p.A + B @ ctrl.D @ p.C, B @ ctrl.C], [ctrl.B @ p.C, ctrl.A]]))

    big = lambda z: np.sort(np.abs(z[np.abs(z) > 1e-6]))  # noqa: E731  (the open gust lines' queues sit at 0)
    np.testing.assert_allclose(big(closed(p4, list(S.AILERONS))), big(closed(p2, [0, 1])), rtol=1e-9)
    # The gust lines reach the accelerometers through their mass line, as the ailerons' do.
    D = np.asarray(S.aeroelastic_ss(em, U, rho, stingers=range(4)).D)
    a, g = math.exp(-2 * math.pi * BANDWIDTH_HZ * S.DT), amplifier_blend(AMPLIFIER_BANDWIDTH_HZ, S.DT)
    nx = p4.A.shape[0] - 4 - 8
    np.testing.assert_allclose(p4.C[:, nx + 4:nx + 8], (1 - a) * (1 - g) * D, rtol=1e-12)
    assert np.max(np.abs(D[:, [0, 2]])) > 0.1 * np.max(np.abs(D[:, [1, 3]]))
    for bad in ((), (1, 1), (0, 4)):
        with pytest.raises(ValueError, match="sampled plant inputs"):
            S.sampled_plant(em, U, rho, inputs=bad)


def test_configuration_models_keep_every_mode_below_the_asked_frequency(emulation_model):
    import rig

    em, _ = emulation_model
    _, model = S.configuration_models(max_mode_hz=75.0)
    wide = model(0)
    article = rig.build_article(rig.model.params.load(), rig.model.configurations.Configuration(0, "nominal"))
    f = rig.normal_modes(article.model, article.qpos_eq).frequencies_hz
    assert wide.tm.basis.m == int(np.sum(f < 75.0)) > em.tm.basis.m
    np.testing.assert_allclose(wide.tm.basis.frequencies_hz[:em.tm.basis.m], em.tm.basis.frequencies_hz, rtol=1e-9)
    for bad in (0.0, -5.0, float("nan"), True):
        with pytest.raises(ValueError, match=f"max_mode_hz {bad!r}"):
            S.configuration_models(max_mode_hz=bad)
