"""hydronet: vehicles with hydraulically interconnected suspensions.

Quick start::

    import hydronet
    circuit = hydronet.load_circuit("circuits/rhis.toml")
    print(hydronet.mode_stiffness(circuit).stiffness)
    print(hydronet.check(circuit).decoupled)
"""
from .check import CheckResult, check
from .coupler import LinearSystem, couple
from .modal import modal_analysis
from .errors import CircuitFileError, ConnectivityError, HydronetError, NumericalError
from .loader import Circuit, load_circuit, parse_circuit
from .model import SuspensionModel
from .modes import MODES
from .stiffness import StiffnessResult, mode_stiffness
from .symbolic import Derivation, derive
from .vehicle import Vehicle, load_vehicle

__version__ = "0.1.0"

__all__ = ["CheckResult", "Circuit", "CircuitFileError", "ConnectivityError", "Derivation",
           "HydronetError", "LinearSystem", "MODES", "NumericalError", "StiffnessResult",
           "SuspensionModel", "Vehicle", "check", "couple", "derive", "load_circuit",
           "load_vehicle", "modal_analysis", "mode_stiffness", "parse_circuit"]
