"""hydrolink: interconnected hydro-pneumatic vehicle suspensions (Liu 1994), simulated by a
C++/CVODE core.

    import hydrolink as hl
    cfg = hl.preset("IC-3")
    road = hl.excitation.half_sine(height=0.05, duration=0.2, start=0.1, wheels="out-of-phase")
    res = hl.simulate(cfg, road=road, t_end=3.0)
    res.roll.max()
"""

from . import _core, analysis, batch, distributed, excitation, outputs, validity
from .analysis import metrics, roads
from .analysis.frequency_response import (Peak, Resonances, Transmissibility, linear_transmissibility, resonances,
                                          transmissibility)
from .analysis.modes import Mode, modes
from .analysis.static import (DamperCharacteristic, NaturalFrequencies, StaticEquilibrium, StaticProperties,
                              damper_characteristic, damping_force_curve, natural_frequencies,
                              roll_stiffness_curve, static_equilibrium, static_properties, suspension_rate_curve)
from .batch import JobError, run_batch
from .compressible import FIDELITIES, CompressibleHydraulics
from .config import DISPLAY_NAMES, G, LAYOUTS, PRESETS, Config, anti_roll_bar_stiffness, preset
from .dampers import MultiStageDamper, TableDamper
from .fmi import export_fmu
from .full_vehicle import LAYOUTS as FULL_LAYOUTS, FullResult, FullVehicle, mode_properties
from .hardware import Axle, Circuit, Node, Strut
from .manoeuvre_files import Manoeuvre, manoeuvre_from_csv
from .vehicle_file import VehicleFileError, load_vehicle, save_vehicle, vehicle_names
from .simulation import Result, simulate
from .solver import SimulationError
from .validity_warning import ModelValidityWarning

__version__ = "0.1.0"

__all__ = [
    "Config", "preset", "MultiStageDamper", "TableDamper", "CompressibleHydraulics", "FIDELITIES", "PRESETS", "DISPLAY_NAMES", "LAYOUTS", "FULL_LAYOUTS", "anti_roll_bar_stiffness",
    "G", "simulate", "Result", "SimulationError", "ModelValidityWarning", "FullVehicle", "FullResult", "mode_properties",
    "Axle", "Strut", "Circuit", "Node", "load_vehicle", "save_vehicle", "vehicle_names", "VehicleFileError",
    "excitation", "Manoeuvre", "manoeuvre_from_csv", "analysis", "roads", "metrics", "batch", "distributed", "run_batch", "JobError", "validity",
    "static_properties", "StaticProperties", "static_equilibrium", "StaticEquilibrium",
    "natural_frequencies", "NaturalFrequencies", "modes", "Mode",
    "suspension_rate_curve", "roll_stiffness_curve", "damping_force_curve", "damper_characteristic",
    "transmissibility", "linear_transmissibility", "resonances", "Transmissibility", "Resonances", "Peak",
    "export_fmu",
]
