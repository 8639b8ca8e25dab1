"""plot: matplotlib without a display, and the panels tools/figures has drawn
(it prints each with its point count and fails on an empty one)."""
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401

PANELS = {}


def panel(name, n):
    """Counts n points into the panel called name."""
    PANELS[name] = PANELS.get(name, 0) + int(n)


def grid(rows, cols, width, height):
    """A figure of rows x cols axes (at least one row and column), each
    width x height inches, the axes always a 2-d array."""
    rows, cols = max(rows, 1), max(cols, 1)
    return plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False)


def save(fig, d, name, dpi, title=None):
    """Writes the figure as d.out/name, with a suptitle and tight layout
    where title is given, and closes it."""
    if title is not None:
        fig.suptitle(title, fontsize=9)
        fig.tight_layout()
    fig.savefig(os.path.join(d.out, name), dpi=dpi)
    plt.close(fig)


def label(ax, title, xlabel=None, ylabel=None):
    """An axes' labels, its title (small) and its legend (smaller)."""
    if xlabel is not None:
        ax.set_xlabel(xlabel)
    if ylabel is not None:
        ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=8)
    ax.legend(fontsize=6)
