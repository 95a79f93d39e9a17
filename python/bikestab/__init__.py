"""bikestab: exact and fast linear stability analysis of bicycles and motorcycles.

The numerics live in the Rust core (``bikestab._core``); this package adds files,
tables, plots and a command line.
"""

from bikestab._core import __version__
from bikestab.aero import Aero
from bikestab.bicycle import PARAMETER_NAMES, Bicycle, bundled_names
from bikestab.errors import InvalidParameterError
from bikestab.extended import Extended
from bikestab.modes import FrequencyResponse, Indexes, ModalAnalysis, ModeShape, Sweep
from bikestab.rider_lean import RiderLean
from bikestab.sim import Cubic, Disturbance, Response, Saturation, response_metrics, simulate
from bikestab.speeds import parse_speeds, speed_range
from bikestab.tyres import Compliance, Tyre
from bikestab.vehicle import Vehicle, vehicle
from bikestab.whipple import CriticalSpeeds, Whipple, eigenvalues

__all__ = [
    "PARAMETER_NAMES",
    "Aero",
    "Tyre",
    "Bicycle",
    "Compliance",
    "Disturbance",
    "Response",
    "RiderLean",
    "Saturation",
    "Cubic",
    "CriticalSpeeds",
    "Extended",
    "FrequencyResponse",
    "InvalidParameterError",
    "Indexes",
    "ModalAnalysis",
    "ModeShape",
    "Sweep",
    "Vehicle",
    "Whipple",
    "__version__",
    "bundled_names",
    "eigenvalues",
    "parse_speeds",
    "response_metrics",
    "simulate",
    "speed_range",
    "vehicle",
]
