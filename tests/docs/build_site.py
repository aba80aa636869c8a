#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Builds the documentation site and fails on what would make it wrong (ctest: docs_site).

    build_site.py --out build/docs          (PYTHONPATH must import the built gics)

1. Every public name of gics (gics.__all__, gics.procedural, gics.dataset.__all__), and every
   public method and property of its classes, has a docstring: pybind11's signature line
   alone does not count.
2. docs/reference/python.rst lists every public name once, and only existing ones (a page that
   lost or gained no entry when the package changed is stale).
3. Every relative link and image of README.md and docs/**/*.md names a file that exists.
4. sphinx-build -W (every warning an error) builds docs/ into OUT/html, the Python reference
   from the docstrings by autodoc.
"""

import argparse
import inspect
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
REFERENCE = os.path.join("docs", "reference", "python.rst")
# pybind11's own text: a signature line ("name(a: int) -> float"), "Overloaded function.", and
# the numbered signatures of overloads.
SIGNATURE = re.compile(r"^\s*(\d+\.\s+)?[A-Za-z_][\w.]*\(.*\)(\s*->\s*.+)?\s*$")


def has_text(doc):
    if not doc:
        return False
    lines = [l for l in doc.splitlines() if l.strip() and l.strip() != "Overloaded function."]
    return any(not SIGNATURE.match(l) for l in lines)


def public_names():
    import gics
    import gics.dataset

    names = {}
    for name in gics.__all__:
        value = getattr(gics, name)
        if inspect.ismodule(value) and name != "procedural":
            continue  # gics.plotting, gics.dataset: their public names are listed on their own
        names["gics." + name] = value
    for name, value in vars(gics.procedural).items():
        if not name.startswith("_") and callable(value):
            names["gics.procedural." + name] = value
    for name in gics.dataset.__all__:
        names["gics.dataset." + name] = getattr(gics.dataset, name)
    return names


def missing_docstrings(names):
    missing = []
    for qualified, value in sorted(names.items()):
        if not has_text(getattr(value, "__doc__", None)):
            missing.append(qualified)
        if not inspect.isclass(value) or issubclass(value, BaseException):
            continue
        for member, attribute in vars(value).items():
            if member.startswith("_") and member != "__init__":
                continue
            if member == "__init__" and not has_text(getattr(attribute, "__doc__", None)):
                # A constructor documented in the class docstring is enough.
                continue
            if isinstance(attribute, property) or callable(attribute) or \
                    type(attribute).__name__ in ("instancemethod", "staticmethod", "classmethod"):
                if not has_text(getattr(attribute, "__doc__", None)):
                    missing.append(f"{qualified}.{member}")
    return missing


def reference_problems(names):
    text = open(os.path.join(ROOT, REFERENCE), encoding="utf-8").read()
    listed = re.findall(r"^\.\. auto(?:function|class|exception|data|module):: (\S+)", text, re.M)
    problems = []
    documented = set(listed)
    for name in sorted(names):
        covered = name in documented or ("gics.procedural" in documented and
                                         name.startswith("gics.procedural."))
        if not covered:
            problems.append(f"{REFERENCE}: {name} is not listed (the page is stale)")
    for name in sorted(documented):
        if name not in names and name not in ("gics", "gics.dataset", "gics.procedural"):
            problems.append(f"{REFERENCE}: lists {name}, which gics does not have")
    for name in sorted({n for n in listed if listed.count(n) > 1}):
        problems.append(f"{REFERENCE}: lists {name} twice")
    return problems


LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


def link_problems():
    pages = [os.path.join(ROOT, "README.md")]
    for folder, _, files in os.walk(os.path.join(ROOT, "docs")):
        pages += [os.path.join(folder, f) for f in files if f.endswith(".md")]
    problems = []
    for page in sorted(pages):
        text = open(page, encoding="utf-8").read()
        text = re.sub(r"```.*?```", "", text, flags=re.S)  # links inside code are code
        for target in LINK.findall(text):
            if re.match(r"^[a-z]+:", target) or target.startswith("#"):
                continue  # a URL or an anchor on the same page
            path = target.split("#")[0]
            resolved = os.path.normpath(os.path.join(os.path.dirname(page), path))
            if not os.path.exists(resolved):
                problems.append(f"{os.path.relpath(page, ROOT)}: links to {target}, which does "
                                "not exist")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, help="where html/ and doctrees/ go")
    parser.add_argument("--no-sphinx", action="store_true", help="only the checks 1 to 3")
    args = parser.parse_args()

    try:
        import myst_parser  # noqa: F401
        import sphinx  # noqa: F401
    except ImportError as e:
        print(f"docs: {e.name} is not installed (scripts/setup installs python3-sphinx and "
              "python3-myst-parser): skipped")
        return 77
    names = public_names()
    problems = [f"{n}: no docstring" for n in missing_docstrings(names)]
    problems += reference_problems(names)
    problems += link_problems()
    for p in problems:
        print(p)
    if problems:
        print(f"docs: {len(problems)} problem(s)")
        return 1
    print(f"docs: {len(names)} public names documented and listed; every link resolves")
    if args.no_sphinx:
        return 0
    run = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
         "-d", os.path.join(args.out, "doctrees"), os.path.join(ROOT, "docs"),
         os.path.join(args.out, "html")])
    if run.returncode != 0:
        print("docs: sphinx-build reported warnings or errors (above)")
        return 1
    print(f"docs: site built into {os.path.join(args.out, 'html')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
