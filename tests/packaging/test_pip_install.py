#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Installs gics as a user would and uses it from outside the tree (ctest: python_pip_install).

    test_pip_install.py --source . --build build

1. `pip install --no-build-isolation --no-index .` into a fresh virtual environment (with the
   system site packages, for Debian's numpy, setuptools and wheel), with GICS_CMAKE_BUILD_DIR set
   to the build folder so that nothing is compiled again; then, from a folder outside the tree:
   `import gics` comes from the environment, a geodesic on a flat patch is the straight-line
   distance, the package holds app/python/gics/'s Python files and the extension, gics-dataset
   runs with the environment's python, gics (and gics-viewer where it is built) run and say the
   package's version, `pip show` gives the version and numpy, `pip uninstall` removes all of it.
   setuptools leaves nothing in the source tree, nor its own folders at the top of the build.
2. `cmake --install`: to a scratch prefix (sysconfig's platlib there, importable on PYTHONPATH,
   the programs in bin/), to ~/.local under a scratch HOME (the user site: a plain `import gics`
   finds it), and with DESTDIR to the configured prefix (a folder the interpreter searches).

Exit status 0 passed, 1 failed (the scratch folder is kept and named), 77 skipped (no venv).
"""

import argparse
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

failures = []


def check(condition, what):
    print(("ok: " if condition else "FAILED: ") + what, flush=True)
    if not condition:
        failures.append(what)
    return condition


def run(command, cwd, env, expect=0):
    shown = " ".join(command).replace("\n", "; ")
    start = time.monotonic()
    done = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=900)
    output = done.stdout + done.stderr
    took = time.monotonic() - start
    if expect is not None and done.returncode != expect:
        print(f"FAILED: {shown}: exit {done.returncode} ({took:.1f} s); output:\n" +
              "\n".join("    " + line for line in output.rstrip().splitlines()[-40:]), flush=True)
        failures.append(shown)
    else:
        print(f"ran ({took:.1f} s): {shown}", flush=True)
    return done.returncode, done.stdout, output


def clean_env(**extra):
    """The environment without the caller's pip configuration, Python paths and CMake options."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith("PIP_") and k not in ("PYTHONPATH", "PYTHONHOME", "PYTHONNOUSERSITE",
                                                     "PYTHONUSERBASE", "VIRTUAL_ENV", "CMAKE_ARGS",
                                                     "GICS_CMAKE_BUILD_DIR", "DESTDIR")}
    env.update(PIP_CONFIG_FILE=os.devnull, PIP_DISABLE_PIP_VERSION_CHECK="1", PIP_NO_CACHE_DIR="1",
               PYTHONDONTWRITEBYTECODE="1")
    env.update(extra)
    return env


def under(path, folder):
    path, folder = os.path.realpath(path), os.path.realpath(folder)
    return os.path.commonpath([path, folder]) == folder


def setuptools_leftovers(source, build):
    """What setuptools would write in the source tree or at the top of the build folder."""
    found = glob.glob(os.path.join(source, "*.egg-info")) + glob.glob(
        os.path.join(source, "app", "python", "*.egg-info")) + glob.glob(
        os.path.join(source, "build-pip"))
    for pattern in ("lib.*", "temp.*", "bdist.*", "scripts-*", "*.egg-info"):
        found += glob.glob(os.path.join(build, pattern))
    return set(found)


def package_files(folder):
    """The package's files, relative to it, without byte code."""
    files = set()
    for top, dirs, names in os.walk(folder):
        dirs[:] = [d for d in dirs if d != "__pycache__"]
        files |= {os.path.relpath(os.path.join(top, n), folder) for n in names}
    return files


def read_manifest(build):
    manifest = {}
    with open(os.path.join(build, "gics-pip.txt"), encoding="utf-8") as f:
        for line in f:
            key, _, value = line.rstrip("\n").partition("=")
            manifest[key] = value
    return manifest


def cache_value(build, name):
    with open(os.path.join(build, "CMakeCache.txt"), encoding="utf-8") as f:
        for line in f:
            m = re.match(rf"^{re.escape(name)}:[A-Z]+=(.*)$", line.rstrip("\n"))
            if m:
                return m.group(1)
    return ""


def python_value(python, code, env, *args):
    return subprocess.run([python, "-c", code, *args], env=env, capture_output=True, text=True,
                          check=True).stdout.strip()


def pip_install(source, build, scratch, version, expected_py):
    venv = os.path.join(scratch, "venv")
    done = subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", venv],
                          capture_output=True, text=True)
    if done.returncode != 0:
        print("python3 -m venv failed (python3-venv not installed?): skipped\n" + done.stdout +
              done.stderr)
        sys.exit(77)
    python, bin_dir = os.path.join(venv, "bin", "python"), os.path.join(venv, "bin")
    before = setuptools_leftovers(source, build)
    env = clean_env(GICS_CMAKE_BUILD_DIR=build)
    run([python, "-m", "pip", "install", "--no-build-isolation", "--no-index", "."], source, env)
    check(setuptools_leftovers(source, build) == before,
          "setuptools wrote nothing into the source tree nor at the top of the build folder")

    outside = os.path.join(scratch, "elsewhere")
    os.mkdir(outside)
    env = clean_env()
    _, out, _ = run([python, "-c",
                     "import gics, json; print(json.dumps([gics.__file__, gics.__version__]))"],
                    outside, env)
    where, got_version = json.loads(out) if out.strip() else ("", "")
    site = python_value(python, "import sysconfig; print(sysconfig.get_path('platlib'))", env)
    check(under(where, site) and not under(where, source) and not under(where, build),
          f"import gics from the environment's {site} ({where})")
    check(got_version == version, f"gics.__version__ is {version} ({got_version})")

    # Smoke test: on a flat patch the exact geodesic distance is the straight-line distance.
    _, out, _ = run([python, "-c", (
        "import gics, numpy as np\n"
        "mesh = gics.procedural.plane_patch(1.0, 1.0, 12, 12)\n"
        "d = gics.geodesic_distance(mesh, 0, method='exact')\n"
        "V = np.asarray(mesh.V)\n"
        "print(len(d), float(np.abs(d - np.linalg.norm(V - V[0], axis=1)).max()))")], outside, env)
    if check(len(out.split()) == 2, "a geodesic distance on gics.procedural.plane_patch"):
        count, error = out.split()
        check(int(count) == 13 * 13 and float(error) < 1e-9,
              f"exact distances on the 13x13 patch are Euclidean ({count} vertices, error {error})")

    installed = package_files(os.path.join(site, "gics"))
    suffix = python_value(python, "import sysconfig; print(sysconfig.get_config_var('EXT_SUFFIX'))",
                          env)
    check(installed == expected_py | {"_gics" + suffix},
          f"the environment holds app/python/gics/'s {len(expected_py)} Python files and "
          f"_gics{suffix}"
          f" (extra: {sorted(installed - expected_py - {'_gics' + suffix})}, missing: "
          f"{sorted(expected_py - installed)})")

    script = os.path.join(bin_dir, "gics-dataset")
    code, out, _ = run([script, "--help"], outside, env)
    check(code == 0 and "descriptors" in out, "venv/bin/gics-dataset --help")
    with open(script, encoding="utf-8") as f:
        shebang = f.readline().strip()
    check(shebang.startswith("#!" + bin_dir + os.sep + "python"),
          f"gics-dataset runs with the environment's python ({shebang})")
    programs = [os.path.basename(p) for p in read_manifest(build)["programs"].split(";") if p]
    check("gics" in programs, f"the build packages gics ({programs})")
    for name in programs:
        program = os.path.join(bin_dir, name)
        check(os.access(program, os.X_OK), f"venv/bin/{name} is installed, executable")
        run([program, "--help"], outside, clean_env(QT_QPA_PLATFORM="offscreen"))
        _, out, _ = run([program, "--version"], outside, clean_env(QT_QPA_PLATFORM="offscreen"))
        check(out.split() == [name, version], f"{name} --version says {version} ({out.strip()})")

    _, out, _ = run([python, "-m", "pip", "show", "gics"], outside, env)
    check(re.search(rf"^Version: {re.escape(version)}$", out, re.M) is not None
          and re.search(r"^Requires: numpy$", out, re.M) is not None,
          "pip show gics: the version, Requires: numpy")
    run([python, "-m", "pip", "uninstall", "-y", "gics"], outside, env)
    left = [n for n in ["gics-dataset"] + programs if os.path.exists(os.path.join(bin_dir, n))]
    check(not left and not os.path.exists(os.path.join(site, "gics")),
          f"pip uninstall removes the package and the programs (left: {left})")
    run([python, "-c", "import gics"], outside, env, expect=1)


def cmake_install(build, scratch, expected_py, configured_dir):
    """cmake --install: PREFIX/<dir>/gics with the Python files and _gics, bin/ with the programs;
    returns <dir>."""
    manifest = read_manifest(build)
    python, extension = manifest["python"], os.path.basename(manifest["extension"])

    def install(prefix, root, **extra):
        env = clean_env(**extra)
        command = ["cmake", "--install", build] + (["--prefix", prefix] if prefix else [])
        run(command, scratch, env)
        found = [os.path.join(top, "__init__.py") for top, _, names in os.walk(root)
                 if os.path.basename(top) == "gics" and "__init__.py" in names]  # .local too
        if not check(len(found) == 1,
                     f"cmake --install puts one gics package under {root} ({found})"):
            return None
        package = os.path.dirname(found[0])
        check(package_files(package) == expected_py | {extension},
              f"{package}: the Python files and {extension}")
        return os.path.dirname(package)

    # A scratch prefix no interpreter searches: sysconfig's platlib there, on PYTHONPATH.
    prefix = os.path.join(scratch, "prefix")
    folder = install(prefix, prefix)
    if folder:
        platlib = python_value(
            python, "import sys, sysconfig; p = sys.argv[1]; print(sysconfig.get_path('platlib', "
            "'posix_prefix', vars={'base': p, 'platbase': p}))", clean_env(), prefix)
        expected = os.path.join(prefix, configured_dir) if configured_dir else platlib
        check(os.path.realpath(folder) == os.path.realpath(expected),
              f"a scratch prefix gets {os.path.relpath(expected, prefix)} "
              f"({os.path.relpath(folder, prefix)})")
        _, out, _ = run([python, "-c", "import gics; print(gics.__file__)"], scratch,
                        clean_env(PYTHONPATH=folder))
        check(under(out.strip(), folder),
              f"PYTHONPATH=PREFIX/{os.path.relpath(folder, prefix)} imports it")
        for name in [os.path.basename(p) for p in manifest["programs"].split(";") if p]:
            check(os.access(os.path.join(prefix, "bin", name), os.X_OK), f"PREFIX/bin/{name}")
        run([os.path.join(prefix, "bin", "gics"), "--help"], scratch, clean_env())
        script = os.path.join(prefix, "bin", "gics-dataset")
        with open(script, encoding="utf-8") as f:
            check(f.readline().strip() == "#!" + python, f"PREFIX/bin/gics-dataset runs {python}")
        code, out, _ = run([script, "--help"], scratch, clean_env(PYTHONPATH=folder))
        check(code == 0 and "descriptors" in out, "PREFIX/bin/gics-dataset --help")

    if configured_dir:
        print(f"GICS_PYTHON_INSTALL_DIR={configured_dir} is set: the interpreter's folders are "
              "not checked")
        return
    # ~/.local: the user site, which the interpreter searches (README.md's install).
    home = os.path.join(scratch, "home")
    os.mkdir(home)
    env = clean_env(HOME=home)
    if python_value(python, "import site; print(site.ENABLE_USER_SITE)", env) == "True":
        folder = install(os.path.join(home, ".local"), home, HOME=home)
        user_site = python_value(python, "import site; print(site.getusersitepackages())", env)
        check(folder is not None and os.path.realpath(folder) == os.path.realpath(user_site),
              f"--prefix ~/.local gets the user site {user_site} ({folder})")
        _, out, _ = run([python, "-c", "import gics; print(gics.__file__)"], scratch, env)
        check(under(out.strip(), user_site), "a plain `import gics` finds it in the user site")
    else:
        print("the user site is off for this interpreter: ~/.local not checked")

    # The configured prefix (/usr/local), staged with DESTDIR: a folder the interpreter searches.
    configured = cache_value(build, "CMAKE_INSTALL_PREFIX")
    stage = os.path.join(scratch, "stage")
    folder = install(None, stage, DESTDIR=stage)
    searched = json.loads(python_value(python, "import sys, json; print(json.dumps(sys.path))",
                                       clean_env()))
    searched = [os.path.realpath(p) for p in searched
                if p.endswith("-packages") and under(p, configured)]
    if folder and searched:
        target = os.path.join(configured, os.path.relpath(folder, stage + configured))
        check(os.path.realpath(target) in searched,
              f"{configured} (DESTDIR): {target}, which {python} searches")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--source", required=True, help="the repository root")
    parser.add_argument("--build", required=True, help="the configured and built CMake folder")
    args = parser.parse_args()
    source, build = os.path.abspath(args.source), os.path.abspath(args.build)
    with open(os.path.join(source, "app", "python", "gics", "__init__.py"), encoding="utf-8") as f:
        version = re.search(r'^__version__ = "([0-9.]+)"$', f.read(), re.M).group(1)
    expected_py = {p for p in package_files(os.path.join(source, "app", "python", "gics"))
                   if p.endswith(".py")}
    scratch = tempfile.mkdtemp(prefix="gics-pip-install-")
    start = time.monotonic()
    pip_install(source, build, scratch, version, expected_py)
    cmake_install(build, scratch, expected_py, cache_value(build, "GICS_PYTHON_INSTALL_DIR"))
    took = time.monotonic() - start
    if failures:
        print(f"{len(failures)} check(s) failed ({took:.1f} s); scratch folder kept: {scratch}")
        return 1
    shutil.rmtree(scratch, ignore_errors=True)
    print(f"pip install and cmake --install: every check passed ({took:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
