"""Figures of results (matplotlib, no screen needed)."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .files import save_figure  # noqa: E402


def plot_outputs(results, path, title: str = "") -> None:
    """Draw every output of ``results`` (a Result or a list of them, one line
    each, labelled by engine) against time, one panel per output, to ``path``."""
    results = results if isinstance(results, (list, tuple)) else [results]
    names = list(results[0].outputs)
    fig, axes = plt.subplots(len(names), 1, figsize=(7, 2.4 * len(names)), sharex=True, squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        for r in results:
            ax.plot(r.times, r.outputs[name], label=r.engine)
        ax.set_ylabel(f"{name} ({results[0].units[name]})")
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend()
    axes[-1, 0].set_xlabel(f"{results[0].time_label} (s)" if results[0].step else results[0].time_label)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path)


def plot_comparison(results, path, title: str = "", names=None) -> None:
    """Outputs ``names`` (default: all) of ``results`` (Results on the same sample times,
    the first the reference) on the same axes, one line per engine, and beneath, each
    other result's difference from the first; one column per output, to ``path``."""
    reference = results[0]
    names = list(reference.outputs) if names is None else list(names)
    fig, axes = plt.subplots(2, len(names), figsize=(4.6 * len(names) + 1.0, 5.2), sharex=True, squeeze=False,
                             gridspec_kw={"height_ratios": [2, 1]})
    styles = ("-", "--", ":", "-.")
    for col, name in enumerate(names):
        top, bottom = axes[0, col], axes[1, col]
        for k, r in enumerate(results):
            style, colour = styles[k % len(styles)], f"C{k % 10}"
            top.plot(r.times, r[name], style, color=colour, label=r.engine)
            if k:
                bottom.plot(r.times, r[name] - reference[name], style, color=colour, lw=0.8,
                            label=f"{r.engine} − {reference.engine}")
        top.set_ylabel(f"{name} ({reference.units[name]})")
        bottom.set_ylabel(f"difference from {reference.engine}")
        bottom.set_xlabel("time (s)")
        for ax in (top, bottom):
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path)
