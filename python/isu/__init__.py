"""isu: error budgets for the laboratory calibration and alignment of strapdown inertial sensing
units (docs/python.md). The functions are those of the command line: budget, caltime, calibrate,
calibrate_log, apply_calibration, simulate, ...; each returns an isu.Result (a dict)."""
import glob as _glob
import os as _os
import sys as _sys

try:
    from isu._isu import *  # noqa: F401,F403
    from isu._isu import __version__, GeometryError, InputError, Result  # noqa: F401
except ImportError as _e:
    _here = _os.path.dirname(__file__)
    _built = sorted(_os.path.basename(p) for p in _glob.glob(_os.path.join(_here, "_isu*.so")))
    _this = "%s %d.%d (%s)" % (_sys.implementation.name, _sys.version_info[0], _sys.version_info[1], _sys.executable)
    if not _built:
        raise ImportError("isu: its compiled module _isu is not in %s; build it (cmake -DISU_PYTHON=ON, or pip install .)" % _here) from _e
    if "numpy" in str(_e).lower():
        raise ImportError("isu needs NumPy under %s (Debian: python3-numpy; pip: numpy)" % _this) from _e
    raise ImportError("isu: the compiled module here (%s) was built for another Python than this one, %s; build it for this "
                      "interpreter (cmake -DPython3_EXECUTABLE=%s -DISU_PYTHON=ON, or pip install . with it)"
                      % (", ".join(_built), _this, _sys.executable)) from _e

for _cls in (GeometryError, InputError, Result):
    _cls.__module__ = "isu"
