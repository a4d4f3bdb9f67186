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
