"""Figures: functions that draw on a matplotlib Axes they are given (never plt.show()).

One module per topic. :func:`figure` makes a headless figure; :func:`save` writes it.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def figure(nrows=1, ncols=1, width=7.0, height=4.5, **kwargs):
    """A new figure and its axes (width, height in inches), constrained layout."""
    return plt.subplots(nrows, ncols, figsize=(width, height), layout="constrained", **kwargs)


def save(fig, path, dpi=130):
    """Write ``fig`` to ``path`` (PNG) and release it."""
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
