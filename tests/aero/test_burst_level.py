"""The flutter margin's burst levels (rig/aero/burst_level.py): the largest calibrated drive the
pre-test model keeps within the rig's limits, and the twin's response to it."""

from __future__ import annotations

import json

import numpy as np
import pytest

from rig.aero import burst_level as bl, wind_tunnel as wt
from rig.experiment import signals
from rig.hardware import actuators
from rig.hardware.accelerometers import RANGE_G

VF0 = 31.1327  # configuration 0's p-method flutter speed (m/s)
HALF_STROKE = 0.0127 / 2


def test_drive_force_has_the_nominal_deadzone_gain_and_clamp():
    dz = actuators.NOMINAL["deadzone_v"]
    f = bl.drive_force(np.array([0.0, 0.9 * dz, -1.0, 5.0, 20.0]))
    assert f[:2] == pytest.approx([0.0, 0.0])
    assert f[2] == pytest.approx(-(1.0 - dz)) and f[3] == pytest.approx(5.0 - dz) and f[4] == pytest.approx(6.0)


@pytest.mark.parametrize("fraction", [0.6, 0.9])
def test_the_burst_is_the_largest_calibrated_level_within_the_limits(emulation_model, fraction):
    """A 3-cycle burst at the watched root's frequency (0.70 Hz) with 20 s after it: the level
    chosen keeps the predicted peaks within the limits, one step more does not (or it is the
    calibrated range's top), and a limit no level meets is refused with the numbers."""
    em, aero = emulation_model
    pred = bl.Predictor(em, fraction * VF0, aero["density"])
    b = signals.sine_dwell(3 / 0.697, 1.0, frequency_hz=0.697)
    unit = np.zeros((len(b) + 10000, 2))
    unit[:len(b)] = b
    fixed = np.zeros_like(unit)
    v, z, a = bl.largest_amplitude(pred, fixed, unit, HALF_STROKE)
    assert bl.CALIBRATED_V[0] <= v <= bl.CALIBRATED_V[1]
    assert z <= bl.STROKE_FRACTION * HALF_STROKE and a <= bl.ACCEL_FRACTION * RANGE_G
    assert (z, a) == pytest.approx(pred.peaks(v * unit))
    if v < bl.CALIBRATED_V[1]:
        z2, a2 = pred.peaks((v + bl.VOLT_STEP) * unit)
        assert z2 > bl.STROKE_FRACTION * HALF_STROKE or a2 > bl.ACCEL_FRACTION * RANGE_G
    # The peak goes with the force above the deadzone (2 N against 1 N; the deadzone's clipped
    # waveform, not a scaled sine, moves the ratio by a few per cent).
    z1, _ = pred.peaks(2.25 * unit)
    z0, _ = pred.peaks(1.25 * unit)
    assert z1 == pytest.approx(2 * z0, rel=0.06)
    with pytest.raises(bl.ExcitationLimitError, match="0.5 V"):
        bl.largest_amplitude(pred, fixed, unit, 1e-5)


def test_the_twin_follows_the_predicted_peak_of_a_margin_run(tmp_path):
    """Configuration 0 at 0.6 V_f in the truth (about 15 s): the run records both bursts' levels
    and the predicted peak, which the encoders' measured peak matches within 5 % and so stays
    within the stated fraction of the half-stroke (to those 5 %); runs above 0.9 V_f keep BURST_V."""
    import h5py

    test = wt.run_wind_tunnel(0, [0.6 * VF0], tmp_path)
    with h5py.File(next(tmp_path.glob("*.h5")), "r") as f:
        md = json.loads(f.attrs["metadata"])
        enc = f["channels/encoder_m"][:] - f["tare/encoder_m"][:].mean(axis=0)
    assert bl.CALIBRATED_V[0] <= md["partner_amplitude_v"] <= bl.CALIBRATED_V[1]
    assert bl.CALIBRATED_V[0] <= md["amplitude_v"] <= bl.CALIBRATED_V[1]
    predicted = md["predicted_peak_armature_excursion_m"]
    assert predicted <= bl.STROKE_FRACTION * HALF_STROKE
    assert np.abs(enc).max() == pytest.approx(predicted, rel=0.05)
    assert test.results[0].partner is not None
