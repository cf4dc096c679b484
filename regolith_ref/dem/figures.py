"""Figures of DE runs (plotting apart from the numerics): H*(ν) as figure 22 plots it."""

import numpy as np


def deposit_axes(ax, nu, H, label, style="-", color=None):
    """H against ν/π on ``ax``."""
    ax.plot(nu / np.pi, H, style, label=label, color=color)
    ax.set_xlabel("ν/π")
    ax.set_ylabel("H / H₀")
    ax.set_xlim(0, 2)


def deposit_figure(result, path):
    """The initial and final H*(ν) of a DE result."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 3.2))
    deposit_axes(ax, result.nu, result.H[0], "t = 0", ":", "grey")
    deposit_axes(ax, result.nu, result.H[-1], f"DE, t = {result.t[-1]:.3g}", "-", "C1")
    ax.legend(frameon=False)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
