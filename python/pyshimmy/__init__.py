"""pyshimmy: touchdown shimmy of aircraft main landing gears with multi-component (slip and
spin) anisotropic dry friction, from Python and NumPy. Bindings of libshimmy (cffi, API mode):
the same numbers as the `shimmy` command, to the last digit.

    Config        a gear configuration (INI), every key by name
    Spot          the contact spot: friction resultants for arrays of (v1, v2, omega)
    simulate      one touchdown: time series and summary
    Model, Simulation   the steppable touchdown (inputs V and N, save and restore)
    sweep         parameter studies over touchdowns (parallel, resumable)
    stability, eigenvalues   classical shimmy stability (non-holonomic tyre)
    bifurcation   limit cycles and bifurcations by continuation with AUTO-07p
    export_fmu    the gear as an FMI 2.0 FMU (Model Exchange, Co-Simulation)
    ShimmyError, ConfigError   the library's errors
"""
from ._core import ConfigError, ShimmyError, lib
from .analyses import (MODES, BifurcationResult, StabilityMap, StabilityResult, SweepResult,
                       bifurcation, eigenvalues, stability, sweep)
from .config import Config, Key, export_fmu, keys
from .friction import METHODS, PRESSURES, LimitSurface, Resultants, Spot
from .simulation import COLUMNS, STATE, SUMMARY_KEYS, Model, Result, Simulation, simulate

__all__ = ["Config", "Key", "keys", "export_fmu", "Spot", "Resultants", "LimitSurface", "METHODS",
           "PRESSURES", "simulate", "Result", "Model", "Simulation", "COLUMNS", "STATE",
           "SUMMARY_KEYS", "sweep", "SweepResult", "stability", "eigenvalues",
           "StabilityResult", "StabilityMap", "MODES", "bifurcation", "BifurcationResult",
           "ShimmyError", "ConfigError",
           "library_version"]

__version__ = "%d.%d.%d" % (lib.SHIMMY_VERSION_NUMBER // 10000,
                            lib.SHIMMY_VERSION_NUMBER // 100 % 100,
                            lib.SHIMMY_VERSION_NUMBER % 100)


def library_version():
    """The version of the libshimmy loaded at run time (equal to __version__, the one the
    package was built against, or the import would have failed)."""
    from ._core import ffi
    return ffi.string(lib.shimmy_version()).decode()


if lib.shimmy_version_number() != lib.SHIMMY_VERSION_NUMBER:
    raise ImportError("pyshimmy %s was built against libshimmy %s but loaded %s: reinstall it"
                      % (__version__, __version__, library_version()))
