"""mgdriver from Python: the C++ library's runs, sweeps and comparisons, one import away.

    import mgdriver
    r = mgdriver.run("paths/copper_uniaxial_strain_1e3.path")
    r.columns["sxx_MPa"]          # numpy arrays, bit for bit the CLI's CSV
    r.final["T_K"], r.stats["steps"], r.provenance["integrator"]

A *path* argument is a path file (str or os.PathLike), path text (a str holding a newline), or a
``mgdriver.Path`` built in Python.  Everything goes through the library's own parser and driver
(no logic is duplicated here): bad input raises ``InputError`` (file, line, keyword), a run that stops
raises ``RunError`` (time, segment, partial result).  Long calls release the GIL.
"""

from ._errors import InputError, InputWarning, RunError
from ._api import run, check, sweep, compare, Result, SweepResult, CompareResult
from ._material import Material
from ._path import Path
from . import _core

__version__ = _core.version()

__all__ = ["run", "check", "sweep", "compare", "Result", "SweepResult", "CompareResult", "Material", "Path",
           "InputError", "InputWarning", "RunError", "__version__"]
