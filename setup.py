"""Builds the _cohort extension with the project's CMake and packages it with python/cohort/.

The extension is CMake's target cohort_python, configured into build/pip (or, when
COHORT_CMAKE_BUILD_DIR names an already configured build tree such as build/, built there) for
the interpreter running this file. Metadata lives in pyproject.toml.
"""

import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

ROOT = pathlib.Path(__file__).resolve().parent
FIGURES = ROOT / "plot" / "cohort_figures.py"


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        given = os.environ.get("COHORT_CMAKE_BUILD_DIR")
        build_dir = pathlib.Path(given).resolve() if given else ROOT / "build" / "pip"
        if not given:
            generator = ["-G", "Ninja"] if shutil.which("ninja") else []
            subprocess.run(
                ["cmake", "-S", str(ROOT), "-B", str(build_dir), *generator,
                 "-DCMAKE_BUILD_TYPE=Release", "-DCOHORT_BUILD_PYTHON=ON",
                 "-DCOHORT_BUILD_TESTS=OFF", "-DCOHORT_BUILD_APPS=OFF",
                 f"-DPython_EXECUTABLE={sys.executable}"],
                check=True)
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "cohort_python",
                        "--parallel", str(os.cpu_count() or 1)], check=True)
        built = list((build_dir / "python" / "cohort").glob("_cohort*.so"))
        if len(built) != 1:
            raise RuntimeError(f"expected one _cohort extension in {build_dir}/python/cohort, found {built}")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


class BuildPy(build_py):
    """The package's Python files, and the figure script when the source tree has one."""

    def run(self):
        super().run()
        if FIGURES.is_file():
            shutil.copyfile(FIGURES, pathlib.Path(self.build_lib) / "cohort" / FIGURES.name)


# setuptools' own scratch (build/lib..., the egg-info) under build/setuptools, out of the source
# tree and apart from CMake's trees.
SCRATCH = ROOT / "build" / "setuptools"
SCRATCH.mkdir(parents=True, exist_ok=True)

setup(
    options={"build": {"build_base": str(SCRATCH)}, "egg_info": {"egg_base": str(SCRATCH)}},
    packages=["cohort"],
    package_dir={"cohort": "python/cohort"},
    ext_modules=[CMakeExtension("cohort._cohort")],
    cmdclass={"build_ext": CMakeBuild, "build_py": BuildPy},
    zip_safe=False,
)
