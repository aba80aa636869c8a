#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Runs the code blocks of the user guide as a reader would (ctest: docs_guide).

    run_guide.py --build build [--data ../shared/data] README.md docs/guide/*.md

Fenced blocks marked `sh` run with `bash -euo pipefail` (under xvfb-run when they start
gics-viewer), blocks marked `python` as scripts of their own; blocks marked `text`, and blocks
right after a line `<!-- not run: REASON -->`, are shown, not run. Each page runs in order in a
scratch folder laid out like the repository root (resources/, examples/, scripts/ and the
build there, ../shared/data beside it when the corpus is given),
with build/app and build/app/viewer on PATH and the built package on PYTHONPATH, so that
`gics signature resources/meshes/spot.obj ...` works as written. A block that needs the corpus
(../shared/data) is skipped with a message when it is absent. A failing block fails the test,
naming the page and line.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FENCE = re.compile(r"^```(\w*)\s*$")


NOT_RUN = re.compile(r"^<!-- not run: .+ -->\s*$")


def blocks(path):
    """(line, language, code) of every fenced block of the page; a block right after a line
    `<!-- not run: REASON -->` counts as text."""
    out, language, start, code, previous = [], None, 0, [], ""
    for number, line in enumerate(open(path, encoding="utf-8"), 1):
        m = FENCE.match(line.rstrip("\n"))
        if language is None and m:
            language, start, code = m.group(1) or "text", number, []
            if NOT_RUN.match(previous):
                language = "text"
        elif language is not None and line.rstrip("\n") == "```":
            out.append((start, language, "".join(code)))
            language = None
        elif language is not None:
            code.append(line)
        previous = line
    return out


def scratch(data, build):
    top = tempfile.mkdtemp(prefix="gics-guide-")
    repo = os.path.join(top, "repo")
    os.mkdir(repo)
    for name in ("resources", "examples", "scripts"):
        os.symlink(os.path.join(ROOT, name), os.path.join(repo, name))
    os.symlink(build, os.path.join(repo, "build"))  # README.md writes build/app/gics
    if data and os.path.isdir(data):
        os.mkdir(os.path.join(top, "shared"))
        os.symlink(os.path.abspath(data), os.path.join(top, "shared", "data"))
    return top, repo


def run_page(page, env, data, build, timeout):
    top, repo = scratch(data, build)
    failures = ran = skipped = 0
    try:
        for line, language, code in blocks(page):
            if language not in ("sh", "python"):
                continue
            where = f"{os.path.relpath(page, ROOT)}:{line}"
            if "../shared/data" in code and not os.path.isdir(os.path.join(top, "shared", "data")):
                print(f"{where}: skipped (the corpus ../shared/data is absent)")
                skipped += 1
                continue
            if "gics-viewer" in code and not shutil.which("gics-viewer", path=env["PATH"]):
                print(f"{where}: skipped (gics-viewer is not built: GICS_BUILD_VIEWER=OFF)")
                skipped += 1
                continue
            if language == "python":
                script = os.path.join(top, f"block_{line}.py")
                with open(script, "w", encoding="utf-8") as f:
                    f.write(code)
                command = [sys.executable, script]
            else:
                command = ["bash", "-euo", "pipefail", "-c", code]
                if "gics-viewer" in code:
                    command = ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24"] + command
            start = time.monotonic()
            try:
                run = subprocess.run(command, cwd=repo, env=env, capture_output=True, text=True,
                                     timeout=timeout)
                code_ok, output = run.returncode == 0, run.stdout + run.stderr
                status = f"exit {run.returncode}"
            except subprocess.TimeoutExpired as e:
                code_ok, status = False, f"timed out after {timeout} s"
                output = (e.stdout or b"").decode(errors="replace") + (e.stderr or b"").decode(
                    errors="replace")
            seconds = time.monotonic() - start
            ran += 1
            if code_ok:
                print(f"{where}: {language} block ran ({seconds:.1f} s)")
            else:
                failures += 1
                print(f"{where}: {language} block failed ({status}, {seconds:.1f} s):")
                print("    " + code.rstrip().replace("\n", "\n    "))
                print("  output (last 30 lines):")
                for text in output.rstrip().splitlines()[-30:]:
                    print("    " + text)
    finally:
        shutil.rmtree(top, ignore_errors=True)
    return ran, skipped, failures


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", required=True, help="the build folder (build/)")
    parser.add_argument("--data", help="the research corpus (../shared/data), optional")
    parser.add_argument("--timeout", type=int, default=300, help="seconds a block may take")
    parser.add_argument("pages", nargs="+")
    args = parser.parse_args()

    build = os.path.abspath(args.build)
    env = dict(os.environ)
    # `python3` in a block is the interpreter the package was built for (this one), not
    # whichever comes first on PATH (pyenv's, without numpy).
    env["PATH"] = os.pathsep.join(
        [os.path.join(build, "app"), os.path.join(build, "app", "viewer"),
         os.path.dirname(sys.executable), env.get("PATH", "")])
    env["PYTHONPATH"] = os.path.join(build, "python")
    env["MPLBACKEND"] = "Agg"
    env.setdefault("GICS_CACHE_DIR", os.path.join(build, "tests", "docs_guide_cache"))
    env.setdefault("XDG_CONFIG_HOME", os.path.join(build, "tests", "docs_guide_config"))

    totals = [0, 0, 0]
    for page in args.pages:
        for i, n in enumerate(run_page(os.path.abspath(page), env, args.data, build, args.timeout)):
            totals[i] += n
    ran, skipped, failed = totals
    print(f"{ran - failed} passed, {failed} failed, {skipped} skipped")
    return 1 if failed or ran == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
