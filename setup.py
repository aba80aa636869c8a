# SPDX-License-Identifier: MIT
"""The build of `pip install .` (the rest of the metadata is in pyproject.toml).

setuptools' build_ext runs the project's CMake, then the package is what build/python/gics holds:
the _gics extension CMake built and the pure-Python files of app/python/gics/ (its packages,
found by setuptools: the .py files CMake copies); gics and gics-viewer go into the scripts folder
(venv/bin).
The version is gics.__version__, read from app/python/gics/__init__.py (as CMakeLists.txt does).

- GICS_CMAKE_BUILD_DIR=DIR: a build folder already configured (and built) for the installing
  interpreter; only `cmake --build DIR --target gics_python gics [gics-viewer]` runs there,
  which does nothing when it is up to date. setuptools' own files go to DIR/pip/.
- Otherwise a build folder is configured under setuptools' build temp dir, build-pip/ at the
  repository root (kept, so that a second install builds only what changed): Release, Ninja when
  it is installed, for this interpreter, without tests and benchmarks, gics-viewer when Qt 6 is
  found; CMAKE_ARGS from the environment come last (-DGICS_BUILD_VIEWER=OFF, -G ...).

setuptools' folders (build_base, the egg-info) never land in the source tree, nor in build/, the
usual CMake build folder, unless it is GICS_CMAKE_BUILD_DIR (then in build/pip/).
"""

import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, find_packages, setup
from setuptools.command.build import build
from setuptools.command.build_ext import build_ext
from setuptools.command.egg_info import egg_info
from setuptools.errors import SetupError

# After setuptools: its distutils.
from distutils.command.build_scripts import build_scripts  # noqa: E402

ROOT = os.path.dirname(os.path.abspath(__file__))
PACKAGES = "app/python"  # gics/ and its subpackages
MANIFEST = "gics-pip.txt"  # written by app/python/CMakeLists.txt into the build folder


def _version():
    with open(os.path.join(ROOT, PACKAGES, "gics", "__init__.py"), encoding="utf-8") as f:
        found = re.search(r'^__version__ = "([0-9.]+)"$', f.read(), re.M)
    if not found:
        raise SetupError(f'{PACKAGES}/gics/__init__.py: no __version__ = "X.Y.Z" line')
    return found.group(1)


def _given_build_dir():
    folder = os.environ.get("GICS_CMAKE_BUILD_DIR")
    return os.path.abspath(folder) if folder else None


def _setuptools_dir():
    """Where setuptools builds (build_base) and writes the egg-info."""
    given = _given_build_dir()
    return os.path.join(given, "pip") if given else os.path.join(ROOT, "build-pip")


def _run(command, **kwargs):
    print("setup.py: " + " ".join(shlex.quote(str(c)) for c in command), flush=True)
    return subprocess.run(command, check=False, **kwargs)


def _configure(folder):
    user = shlex.split(os.environ.get("CMAKE_ARGS", ""))
    command = ["cmake", "-S", ROOT, "-B", folder, "-DCMAKE_BUILD_TYPE=Release",
               f"-DPython3_EXECUTABLE={sys.executable}", "-DGICS_BUILD_PYTHON=ON",
               "-DGICS_BUILD_TESTS=OFF", "-DGICS_BUILD_BENCH=OFF"]
    configured = os.path.exists(os.path.join(folder, "CMakeCache.txt"))
    if not configured and shutil.which("ninja") and not any(a.startswith("-G") for a in user):
        command += ["-G", "Ninja"]
    viewer_chosen = any(a.startswith("-DGICS_BUILD_VIEWER") for a in user)
    run = _run(command + (["-DGICS_BUILD_VIEWER=ON"] if not viewer_chosen else []) + user,
               capture_output=True, text=True)
    print(run.stdout + run.stderr, flush=True)
    if run.returncode != 0 and not viewer_chosen and "Qt6" in run.stdout + run.stderr:
        print("setup.py: Qt 6 not found: gics without gics-viewer", flush=True)
        run = _run(command + ["-DGICS_BUILD_VIEWER=OFF"] + user)
    if run.returncode != 0:
        raise SetupError(f"CMake could not configure {folder} (its output is above)")


def _read_manifest(folder):
    path = os.path.join(folder, MANIFEST)
    if not os.path.exists(path):  # a build folder configured before setup.py existed
        if _run(["cmake", folder]).returncode != 0 or not os.path.exists(path):
            raise SetupError(f"{folder}: no {MANIFEST} after `cmake {folder}`: is it configured "
                             "with the gics Python package (-DGICS_BUILD_PYTHON=ON)?")
    manifest = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            key, _, value = line.rstrip("\n").partition("=")
            manifest[key] = value
    for key in ("targets", "programs"):
        manifest[key] = [v for v in manifest.get(key, "").split(";") if v]
    return manifest


_built = {}


def _cmake_build(command):
    """Configures (unless GICS_CMAKE_BUILD_DIR is given) and builds, once; returns the manifest:
    the extension, the programs and the interpreter the build is for."""
    if "manifest" in _built:
        return _built["manifest"]
    folder = _given_build_dir()
    if folder:
        if not os.path.exists(os.path.join(folder, "CMakeCache.txt")):
            raise SetupError(f"GICS_CMAKE_BUILD_DIR={folder}: not a configured CMake build folder")
    else:
        build_temp = command.get_finalized_command("build_ext").build_temp
        folder = os.path.join(os.path.abspath(build_temp), "cmake")
        _configure(folder)
    manifest = _read_manifest(folder)
    build_command = ["cmake", "--build", folder, "--config", "Release",
                     "--target", *manifest["targets"]]
    ninja = os.path.exists(os.path.join(folder, "build.ninja"))
    if not ninja and "CMAKE_BUILD_PARALLEL_LEVEL" not in os.environ:  # make: one job by default
        build_command += ["--parallel", str(os.cpu_count() or 1)]
    if _run(build_command).returncode != 0:
        raise SetupError(f"the CMake build in {folder} failed (its output is above)")
    suffix = sysconfig.get_config_var("EXT_SUFFIX")
    if not manifest["extension"].endswith(suffix):
        raise SetupError(
            f"{folder} builds {os.path.basename(manifest['extension'])} for {manifest['python']}, "
            f"not _gics{suffix} for {sys.executable}: configure it with "
            f"-DPython3_EXECUTABLE={sys.executable}, or unset GICS_CMAKE_BUILD_DIR")
    _built["manifest"] = manifest
    return manifest


class Build(build):
    def initialize_options(self):
        super().initialize_options()
        self.build_base = _setuptools_dir()  # not build/, the CMake build folder


class EggInfo(egg_info):
    def finalize_options(self):
        if self.egg_base is None:  # not app/python/ in the source tree
            self.egg_base = _setuptools_dir()
            os.makedirs(self.egg_base, exist_ok=True)
        super().finalize_options()


class BuildExt(build_ext):
    """_gics from the CMake build, instead of compiling sources."""

    def build_extension(self, ext):
        built = _cmake_build(self)["extension"]
        target = self.get_ext_fullpath(ext.name)
        self.mkpath(os.path.dirname(target))
        self.copy_file(built, target)


class BuildScripts(build_scripts):
    """The programs CMake built, copied as they are (build_scripts reads scripts as text)."""

    def get_source_files(self):
        return []

    def run(self):
        self.mkpath(self.build_dir)
        copied = []
        for program in _cmake_build(self)["programs"]:
            copied.append(os.path.join(self.build_dir, os.path.basename(program)))
            self.copy_file(program, copied[-1])
        self._change_modes(copied)


setup(
    version=_version(),
    package_dir={"": PACKAGES},
    packages=find_packages(where=PACKAGES, include=["gics", "gics.*"]),
    ext_modules=[Extension("gics._gics", sources=[])],
    # Placeholders that turn on build_scripts and install_scripts; BuildScripts copies the
    # programs the CMake build lists (gics-viewer only where Qt 6 is).
    scripts=["gics", "gics-viewer"],
    cmdclass={"build": Build, "egg_info": EggInfo, "build_ext": BuildExt,
              "build_scripts": BuildScripts},
)
