"""The CMake build behind `pip install .` (pyproject.toml): configures the project for the Python
that runs pip, builds the module _isu and the solver module, and puts them with the shipped data
into the package:

    isu/__init__.py, isu/_isu.*.so, isu/lib/isu/isu_solver.so, isu/share/isu/cases/...

so that the installed package finds its data and solver beside itself (as an installed prefix does).
ISU_CMAKE_BUILD_DIR names an existing build tree to reuse (the test suite's, configured for the same
interpreter); else the build goes to build-pip/ in the source tree. CMAKE_ARGS adds configure
options; ISU_BUILD_JOBS sets the parallel jobs (default: the processors).
"""
import glob
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = os.environ.get("ISU_CMAKE_BUILD_DIR") or os.path.join(ROOT, "build-pip")
        if not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
            subprocess.check_call(["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release", "-DISU_PYTHON=ON",
                                   "-DISU_BUILD_TESTS=OFF", "-DISU_BUILD_BENCHMARKS=OFF",
                                   "-DPython3_EXECUTABLE=" + sys.executable] + os.environ.get("CMAKE_ARGS", "").split())
        jobs = os.environ.get("ISU_BUILD_JOBS", str(os.cpu_count() or 1))
        subprocess.check_call(["cmake", "--build", build_dir, "-j", jobs, "--target", "isu_python", "isu_solver"])
        # Not isu_data: it re-copies the build tree's share/isu, which tests running beside may be reading;
        # the package's data is copied from the source tree below.
        built = glob.glob(os.path.join(build_dir, "python", "isu", "_isu*.so"))
        suffix = os.path.splitext(self.get_ext_filename("_isu"))[0]
        mine = [p for p in built if os.path.basename(p).startswith(suffix)]
        if not mine:
            raise RuntimeError("isu: %s holds no _isu module for this Python (%s; found %s): configure it with "
                               "-DPython3_EXECUTABLE=%s" % (build_dir, suffix, built, sys.executable))
        target = self.get_ext_fullpath(ext.name)
        package = os.path.dirname(target)
        os.makedirs(package, exist_ok=True)
        shutil.copy2(mine[0], target)
        os.makedirs(os.path.join(package, "lib", "isu"), exist_ok=True)
        shutil.copy2(os.path.join(build_dir, "lib", "isu", "isu_solver.so"), os.path.join(package, "lib", "isu", "isu_solver.so"))
        cases = os.path.join(package, "share", "isu", "cases")
        shutil.rmtree(cases, ignore_errors=True)
        shutil.copytree(os.path.join(ROOT, "cases"), cases)


os.makedirs(os.path.join(ROOT, "build-pip"), exist_ok=True)  # egg_base must exist
setup(ext_modules=[Extension("isu._isu", sources=[])], cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": os.path.join("build-pip", "setuptools")},
               "egg_info": {"egg_base": "build-pip"}})
