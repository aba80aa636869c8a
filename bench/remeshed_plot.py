#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Bar chart of remeshed_study.py runs: the eight measures of each descriptor, plain and
symmetric, from one or more of its --json files.

    /usr/bin/python3 bench/remeshed_plot.py docs/results/remeshed/*.json \\
        --out docs/results/remeshed/measures.svg
"""

import argparse
import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

MEASURES = [("CMC@10", "cmc10"), ("C(0.05)", "c005"), ("C(0.25)", "c025"), ("1 − EER", "eer")]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("json", nargs="+")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    rows = {}
    for path in args.json:
        for name, r in json.loads(pathlib.Path(path).read_text())["results"].items():
            rows[name] = r["mean"]
    order = sorted(rows, key=lambda n: (n == "wks", n))
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6), sharey=True)
    width = 0.8 / len(order)
    x = np.arange(len(MEASURES))
    for ax, variant, title in zip(axes, ("plain", "symmetric"), ("plain", "symmetric")):
        for k, name in enumerate(order):
            values = [rows[name][variant][key] for _, key in MEASURES]
            values[-1] = 1.0 - values[-1]  # higher is better everywhere
            ax.bar(x + (k - (len(order) - 1) / 2) * width, values, width, label=name)
        ax.set_xticks(x, [label for label, _ in MEASURES])
        ax.set_ylim(0, 1)
        ax.set_title(f"remeshed TOSCA 5k, 248 pairs, {title}")
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("mean over pairs")
    axes[1].legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out)
    print(f"remeshed_plot: wrote {args.out}")


if __name__ == "__main__":
    main()
