# SPDX-License-Identifier: MIT
"""Plots of gics results with matplotlib (imported only when a plot is asked for)."""


def plot_signature(signature, ax=None, label=None, normalized=None, **style):
    """Plots a gics.Signature as isocontour length over radius on a matplotlib Axes.

    ax: the Axes to draw into (default: the current one). label: the legend entry.
    normalized: the axis labels' units (default: guessed from d_max == 1 and radii <= 1).
    Further keyword arguments go to Axes.plot. Returns the Axes.
    """
    import matplotlib.pyplot as plt  # deferred: matplotlib is needed for plots only

    if ax is None:
        ax = plt.gca()
    if normalized is None:
        normalized = len(signature.radii) > 0 and float(signature.radii[-1]) == 1.0
    ax.plot(signature.radii, signature.lengths, label=label, **style)
    unit = " / d_max" if normalized else " (mesh units)"
    ax.set_xlabel("geodesic radius r" + unit)
    ax.set_ylabel("isocontour length l(r)" + unit)
    if label is not None:
        ax.legend()
    return ax
