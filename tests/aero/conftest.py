"""The aero tests' shared, costly fixture: the nominal configuration's emulation model."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def emulation_model(prm, nominal):
    """(EmulationModel of configuration 0, the [aero] parameters)."""
    from rig.aero import emulation, ironbird, tunnel

    aero = ironbird.aero_parameters(prm.source)
    setup = ironbird.FlutterSetup(prm, aero, aero["mach"], aero["density"], [10.0, 20.0])
    tm = tunnel.build(setup, 0, nominal)
    return emulation.build(tm, nominal), aero
