"""Figures of results; numerics never import this module."""

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from regolith_ref._generated import geometry  # noqa: E402


def deposit_figure(result, path, exaggeration=None):
    """H(ν) with the snapshots, and the final deposit drawn on the ellipse (figure 21 style)."""
    scene = result.scene
    fig, (ax_h, ax_body) = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [1.6, 1]})
    for k, t in enumerate(result.t):
        last = k == len(result.t) - 1
        ax_h.plot(result.nu, result.H[k], lw=1.8 if last else 0.9, color="k" if last else None,
                  label=f"t = {t:g}")
    ax_h.set_xlim(0, 2 * math.pi)
    ax_h.set_xticks([0, math.pi / 2, math.pi, 3 * math.pi / 2, 2 * math.pi],
                    ["0\nmajor", "π/2\nminor", "π\nmajor", "3π/2\nminor", "2π\nmajor"])
    ax_h.set_xlabel("ν")
    ax_h.set_ylabel("H = √g h")
    ax_h.set_title(f"μ_E = {scene.mu_e:g}, ω = {scene.omega:g}, δ = {scene.delta_deg:g}°, N = {scene.cells}")
    ax_h.legend(fontsize=7, ncol=2)
    ax_h.annotate("", xy=(0.95, 0.93), xytext=(0.80, 0.93), xycoords="axes fraction",
                  arrowprops=dict(arrowstyle="->", color="red" if scene.omega >= 0 else "blue"))
    ax_h.text(0.78, 0.93, "ω × r", transform=ax_h.transAxes, ha="right", va="center", fontsize=8)

    nu = np.linspace(0, 2 * math.pi, 721)
    x, y = math.cosh(scene.mu_e) * np.cos(nu), math.sinh(scene.mu_e) * np.sin(nu)
    H = np.interp(nu, np.r_[result.nu - 2 * math.pi, result.nu, result.nu + 2 * math.pi], np.tile(result.H[-1], 3))
    scale = exaggeration or 0.25 * math.sinh(scene.mu_e) / max(float(np.max(H)), 1e-12)
    nx, ny = math.sinh(scene.mu_e) * np.cos(nu), math.cosh(scene.mu_e) * np.sin(nu)
    norm = geometry.sqrt_g(nu, scene.mu_e)
    ax_body.fill(x, y, color="#e8c4c4", lw=0)
    ax_body.fill(np.r_[x, (x + scale * H * nx / norm)[::-1]], np.r_[y, (y + scale * H * ny / norm)[::-1]],
                 color="#e0b000", lw=0)
    ax_body.set_aspect("equal")
    ax_body.axis("off")
    ax_body.set_title(f"final deposit, depth × {scale:.3g}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, format="png", dpi=110, metadata={"Software": None})
    plt.close(fig)
