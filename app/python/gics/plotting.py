# SPDX-License-Identifier: MIT
"""Plots of gics results with matplotlib (imported only when a plot is asked for)."""


def plot_signature(signature, ax=None, label=None, normalized=None, **style):
    """Plots a gics.Signature as isocontour length over radius on a matplotlib Axes.

    ax: the Axes to draw into (default: the current one). label: the legend entry.
    normalized: the axis labels' units (default: guessed from d_max == 1 and radii <= 1).
    Further keyword arguments go to Axes.plot. Returns the Axes.
    """
    import matplotlib.pyplot as plt  # deferred: matplotlib is needed for plots only

    from . import _gics

    if not isinstance(signature, _gics.Signature):
        raise TypeError(f"plot_signature needs a gics.Signature, got {type(signature).__name__}")
    if normalized is not None and not isinstance(normalized, bool):
        raise TypeError(f"normalized must be None, True or False, got {type(normalized).__name__}")
    if ax is None:
        ax = plt.gca()
    elif not hasattr(ax, "plot"):
        raise TypeError(f"ax must be a matplotlib Axes, got {type(ax).__name__}")
    if normalized is None:
        normalized = len(signature.radii) > 0 and float(signature.radii[-1]) == 1.0
    ax.plot(signature.radii, signature.lengths, label=label, **style)
    unit = " / d_max" if normalized else " (mesh units)"
    ax.set_xlabel("geodesic radius r" + unit)
    ax.set_ylabel("isocontour length l(r)" + unit)
    if label is not None:
        ax.legend()
    return ax
