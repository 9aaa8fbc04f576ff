"""hydronet: vehicles with hydraulically interconnected suspensions.

Quick start::

    import hydronet
    circuit = hydronet.load_circuit("circuits/rhis.toml")
    print(hydronet.mode_stiffness(circuit).stiffness)
    print(hydronet.check(circuit).decoupled)
"""
from hydronet.calibration.data import Measurement, read_measurement
from hydronet.calibration.fit import Fit, calibrate
from hydronet.circuit.loader import Circuit, load_circuit, parse_circuit
from hydronet.circuit.modes import MODES
from hydronet.circuit.parameters import grid, with_parameters
from hydronet.circuit.vehicle import Vehicle, load_vehicle
from hydronet.design.sensitivity import SensitivityResult, sensitivity
from hydronet.design.tune import TuneResult, tune
from hydronet.errors import (
           CircuitFileError,
           ConnectivityError,
           HydronetError,
           NumericalError,
)
from hydronet.linear.coupler import LinearSystem, couple
from hydronet.linear.modal import modal_analysis
from hydronet.linear.response import frequency_response, step_response
from hydronet.statics.check import CheckResult, check
from hydronet.statics.curves import static_curves
from hydronet.statics.model import SuspensionModel
from hydronet.statics.stiffness import StiffnessResult, mode_stiffness
from hydronet.statics.symbolic import Derivation, derive
from hydronet.timedomain.simulate import SimulationResult, simulate

__version__ = "0.1.0"

__all__ = ["CheckResult", "Circuit", "CircuitFileError", "ConnectivityError", "Derivation",
           "HydronetError", "LinearSystem", "MODES", "NumericalError", "StiffnessResult",
           "SuspensionModel", "Vehicle", "check", "couple", "derive", "load_circuit",
           "load_vehicle", "modal_analysis", "mode_stiffness", "parse_circuit",
           "SensitivityResult", "SimulationResult", "TuneResult", "frequency_response", "grid",
           "sensitivity", "simulate", "static_curves", "step_response", "tune",
           "with_parameters", "Fit", "Measurement", "calibrate", "read_measurement"]
