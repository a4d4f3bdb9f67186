"""The experiment layer: excitation signals, the controller contract, the 500 Hz DAQ loop, the
interlock, the run record and its HDF5 file. Higher layers import these names from here.

- ``controller``: what the loop needs of a controller, ``DiscreteController`` and its ``.npz``;
- ``record``: ``Run``, ``Channel``, ``Measurement`` and the loop's buffers;
- ``interlock``: the watchdog's limits and its one set of rules;
- ``loop``: ``Rig`` and ``run_experiment``;
- ``signals``: the excitations; ``h5``: the run's HDF5 file.
"""

from rig.experiment.controller import (BUILTIN_CONTROLLERS, Controller, DiscreteController, check_controller,
                                       demo_velocity_feedback, load_controller, random_stable_controller)
from rig.experiment.errors import RigInputError
from rig.experiment.interlock import GrowingResponse, Interlock, InterlockTrip
from rig.experiment.loop import FORCE_LOOKUPS, ROLLOUT_CHUNK_S, TARE_S, Rig, run_experiment
from rig.experiment.record import POSE_RATE_HZ, Channel, Disturbance, Measurement, Run
from rig.hardware.daq import CONTROL_AO, DISTURBANCE_AO

__all__ = ["BUILTIN_CONTROLLERS", "CONTROL_AO", "Channel", "Controller", "DISTURBANCE_AO", "DiscreteController",
           "Disturbance", "FORCE_LOOKUPS", "GrowingResponse", "Interlock", "InterlockTrip", "Measurement", "POSE_RATE_HZ", "ROLLOUT_CHUNK_S", "Rig",
           "RigInputError", "Run", "TARE_S", "check_controller", "demo_velocity_feedback", "load_controller",
           "random_stable_controller", "run_experiment"]
