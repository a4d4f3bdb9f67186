"""The rig-model family's U on the out-of-table modes (rig.analysis.mode_uncertainty, issue 14)."""

import numpy as np
import pytest

from rig.analysis import bag_family, lft, modal_model as mm, mode_uncertainty as mu, robustness
from rig.model.modal import RIGID_BODY_LIMIT_HZ
from rig.model.reference import MODE_NAMES


@pytest.fixture(scope="module")
def surveyed():
    return mu.survey()


def test_twin_fit_reproduces_the_measured_U_of_the_table_modes(surveyed):
    """The rule's standing: the thesis's regression on the twin's survey gives the measured U back."""
    rows = {r[0]: r for r in mu.coefficient_table(surveyed, mu.max_hz())}
    measured = lft.measured_U(MODE_NAMES)
    for n in MODE_NAMES:
        _, _, U, source, fit, _ = rows[n]
        assert source.startswith("measured") and U == measured[n]
        assert fit == pytest.approx(U, rel=0.35), n


def test_out_of_table_modes_below_the_band_take_the_twins_U(surveyed):
    band = mu.max_hz()
    assert band == 50.0  # the ADXL203 output filter's corner
    full = mm.rig_model(surveyed[0].article, surveyed[0].modes)
    f = dict(zip(full.names, full.frequencies_hz))
    U = mu.rig_U(surveyed, band)
    expected = {n for n in full.names if n not in MODE_NAMES and RIGID_BODY_LIMIT_HZ < f[n] < band}
    assert set(U) - set(MODE_NAMES) == expected
    second_torsion = [n for n in expected if 30 < f[n] < 36]
    assert len(second_torsion) == 2
    # The bags lower the second torsion pair, far less than the first (their shapes carry little at the bags).
    for n in second_torsion:
        assert -0.1 < U[n] < 0 and abs(U[n]) < 0.5 * abs(U["torsion_1_sym"])


def test_family_follows_the_out_of_table_modes_of_every_configuration(surveyed):
    """At each configuration's fitted delta (six table modes, measured U) the family puts the tracked
    out-of-table modes where the twin's survey has them; held at their nominal frequencies (the
    family before this rule) they are off by up to 14 %."""
    band = mu.max_hz()
    U = mu.rig_U(surveyed, band)
    names, freqs = mu.tracked_frequencies(surveyed, band)
    full = mm.rig_model(surveyed[0].article, surveyed[0].modes)
    idx = [full.names.index(n) for n in names]
    table = lambda c: np.array([surveyed[c].modes.frequencies_hz[surveyed[c].modes.table[n]] for n in MODE_NAMES])  # noqa: E731
    Um = np.array([U[n] for n in MODE_NAMES])
    family, held = [], []
    for c in range(1, 7):
        delta = robustness.fitted_delta(table(c), table(0), Um)
        family.append(np.asarray(full.perturbed(delta, U).frequencies_hz)[idx] / freqs[c] - 1)
        held.append(np.asarray(full.frequencies_hz)[idx] / freqs[c] - 1)
    family, held = np.array(family), np.array(held)
    assert np.max(np.abs(family)) < 0.06
    assert np.sqrt(np.mean(family ** 2)) < 0.5 * np.sqrt(np.mean(held ** 2))


@pytest.mark.parametrize("read, line, name, why", [
    (mu.max_hz, 'out_of_table_max_hz = { value = 1.0, unit = "Hz", status = "derived" }', "out_of_table_max_hz", "above the suspension"),
    (bag_family.max_moment, 'bag_family_max_moment = { value = -1.0, unit = "1", status = "derived" }', "bag_family_max_moment", "positive"),
])
def test_missing_or_bad_uncertainty_entry_is_refused_naming_the_file(tmp_path, read, line, name, why):
    p = tmp_path / "parameters.toml"
    p.write_text("[material]\n")
    with pytest.raises(mu.UncertaintyParameterError, match=rf"parameters.toml: \[uncertainty\] {name}"):
        read(p)
    p.write_text(f"[uncertainty]\n{line}\n")
    with pytest.raises(mu.UncertaintyParameterError, match=why):
        read(p)


def test_suspension_modes_take_the_thesis_definition_fitted_on_the_twin(surveyed):
    """The flutter margin's rule: the six pendulum modes, named as the flutter analysis names them, each
    with the OLS slope against tau (delta = tau / tau_max); the signs are the physics of bags on springs."""
    rows = {r[0]: r for r in mu.suspension_table(surveyed)}
    assert set(rows) == {f"suspension_{d}" for d in ("x", "y", "z", "roll", "pitch", "yaw")}
    U = {n: r[2] for n, r in rows.items()}
    r2 = {n: r[5] for n, r in rows.items()}
    # Added mass under the same springs lowers heave and sway; added roll inertia (m y^2) lowers roll most.
    assert U["suspension_z"] < -0.01 and U["suspension_y"] < -0.01 and U["suspension_roll"] < 2 * U["suspension_z"]
    # The fore-aft mode is a gravity pendulum: its frequency does not depend on the mass it carries.
    assert abs(U["suspension_x"]) < 0.005
    # tau tracks the bags' total mass over the seven configurations, so the fit is good except for yaw,
    # which moves with where along the chord the bags sit (m x^2), not with their moment.
    assert min(v for n, v in r2.items() if n != "suspension_yaw") > 0.95 and r2["suspension_yaw"] < 0.6


def test_suspension_fit_puts_each_configurations_pendulum_modes_where_the_survey_has_them(surveyed):
    """The family as the margin uses it (configuration 0's frequencies times 1 + U delta) at
    delta = tau / tau_max puts every configuration's suspension modes within 1.1 % of the survey;
    held nominal (the thesis-only U) they are off by up to 8.8 % (roll)."""
    names, freqs = mu.suspension_frequencies(surveyed)
    rows = mu.suspension_table(surveyed)
    assert [r[0] for r in rows] == names and np.allclose([r[1] for r in rows], freqs[0])
    u = np.array([r[2] for r in rows])
    tau_max = max(s.moment_kg_m for s in surveyed.values())
    family = np.array([freqs[0] * (1 + u * s.moment_kg_m / tau_max) / freqs[c] - 1 for c, s in surveyed.items()])
    held = np.array([freqs[0] / freqs[c] - 1 for c in surveyed])
    assert np.max(np.abs(family)) < 0.011 and np.max(np.abs(held)) > 0.08


def test_flutter_rule_is_read_from_the_parameter_file_and_thesis_keeps_the_table_modes_only(surveyed, tmp_path):
    assert mu.flutter_rule() == "bag-set"  # the set of sandbag loadings (rig.aero.bag_set), not a U
    thesis = mu.flutter_U(mu.flutter_table(surveyed, "thesis"))
    assert thesis == lft.measured_U(MODE_NAMES)
    twin = mu.flutter_U(mu.flutter_table(surveyed, "twin"))
    assert set(twin) - set(thesis) == {r[0] for r in mu.suspension_table(surveyed)}
    assert not set(twin) & set(mu.rig_U(surveyed, mu.max_hz())) - set(MODE_NAMES)  # the loops' family keeps its own
    p = tmp_path / "parameters.toml"
    p.write_text('[uncertainty]\nflutter_margin_U = { value = "both", status = "derived", source = "x" }\n')
    with pytest.raises(mu.UncertaintyParameterError, match=r"parameters.toml: \[uncertainty\] flutter_margin_U"):
        mu.flutter_rule(p)
    p.write_text('[uncertainty]\nflutter_margin_U = { value = "twin" }\n')
    with pytest.raises(mu.UncertaintyParameterError, match="status"):
        mu.flutter_rule(p)
    for rule in ("both", "bags", "bag-set"):
        with pytest.raises(mu.UncertaintyParameterError, match=f"'{rule}'"):
            mu.flutter_table(surveyed, rule)
