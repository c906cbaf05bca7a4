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


def _over_arrays(function, names):
    """`function` with the keywords `names` taking arrays too: an array (or list) there gives a NumPy
    array of results, one per element, broadcast together where several are arrays
    (isu.budget(latitude=np.array([30, 45, 60])) is three budgets)."""
    import functools

    @functools.wraps(function)
    def over(*args, **kwargs):
        import numpy as np
        arrays = {}
        for n in names:
            if n in kwargs and np.ndim(kwargs[n]) > 0:
                try:
                    arrays[n] = np.asarray(kwargs[n], dtype=float)
                except (TypeError, ValueError):
                    raise InputError("%s: %r is not an array of numbers; allowed: a number or an array of numbers"
                                     % (n, kwargs[n])) from None
        if not arrays:
            return function(*args, **kwargs)
        try:
            grid = np.broadcast(*arrays.values())
        except ValueError:
            raise InputError("%s: the arrays' shapes %s do not broadcast together; allowed: arrays of one shape, or one and "
                             "scalars" % (", ".join(arrays), [a.shape for a in arrays.values()])) from None
        out = np.empty(grid.shape, dtype=object)
        for index, values in zip(np.ndindex(*grid.shape), grid):
            out[index] = function(*args, **dict(kwargs, **{n: float(v) for n, v in zip(arrays, values)}))
        return out
    return over


budget = _over_arrays(budget, ("latitude", "dt_min"))  # noqa: F405
caltime = _over_arrays(caltime, ("latitude",))  # noqa: F405
navigate = _over_arrays(navigate, ("latitude", "dt_min", "duration_min"))  # noqa: F405
design_plan = _over_arrays(design_plan, ("latitude",))  # noqa: F405
