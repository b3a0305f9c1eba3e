#!/usr/bin/python3
"""The one plotting layer of amr (amr/core/plot.hpp): renders figures described in a JSON file to PNG with
matplotlib: the reports' box, bar and line plots and the apps' time series and paths.
Usage: amr_plots.py FIGURES.json OUT_DIR
FIGURES.json: [{"kind": "box"|"line"|"bar"|"grouped_bar", "file", "title", "xlabel", "ylabel", "log", "logx", "equal",
                "categories": [...] (grouped_bar), "width", "height" (inches, 0: automatic),
                "series": [{"label", "x": [...], "y": [...], "color", "style", "width"}],
                "panels": [figures without "file"] (then a grid of "columns" panels)}]"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = plt.get_cmap("tab10").colors


def nan(v):
    return float("nan") if v is None else v


def auto_size(spec):
    series, kind = spec["series"], spec["kind"]
    if kind == "grouped_bar":
        return max(6.4, min(14.0, 2.0 + 0.35 * len(series) * len(spec["categories"]))), 4.2
    if kind == "line":
        return 8.0, 4.2
    return max(6.4, min(14.0, 1.0 + 0.9 * len(series))), 4.2


def draw(ax, spec):
    series, kind = spec["series"], spec["kind"]
    labels = [s["label"] for s in series]
    color = lambda i, s: s.get("color") or COLORS[i % len(COLORS)]
    if kind == "box":
        bp = ax.boxplot([s["y"] for s in series], patch_artist=True, showmeans=True)
        for i, patch in enumerate(bp["boxes"]):
            patch.set_facecolor(color(i, series[i]))
            patch.set_edgecolor("black")
        for median in bp["medians"]:
            median.set_color("black")
        ax.set_xticks(range(1, len(series) + 1), labels, rotation=20, ha="right")
    elif kind == "grouped_bar":
        cats = spec["categories"]
        w = 0.8 / max(1, len(series))
        for i, s in enumerate(series):
            xs = [c + (i - (len(series) - 1) / 2) * w for c in range(len(cats))]
            ax.bar(xs, [nan(v) for v in s["y"]], width=w, color=color(i, s), edgecolor="black", linewidth=0.5,
                   label=s["label"])
        ax.set_xticks(range(len(cats)), cats)
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=min(3, len(series)), frameon=False)
    elif kind == "bar":
        ax.bar(range(len(series)), [nan(s["y"][0]) for s in series], color=[color(i, s) for i, s in enumerate(series)],
               edgecolor="black")
        ax.set_xticks(range(len(series)), labels, rotation=20, ha="right")
    else:
        for i, s in enumerate(series):
            ax.plot([nan(v) for v in s["x"]], [nan(v) for v in s["y"]], s.get("style") or "-", color=color(i, s),
                    linewidth=s.get("width", 1.5), label=s["label"])
        if any(s["label"] for s in series):
            ax.legend(fontsize=8, loc="best")
        if spec.get("equal"):
            ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(spec.get("title", ""))
    ax.set_xlabel(spec.get("xlabel", ""))
    ax.set_ylabel(spec.get("ylabel", ""))
    if spec.get("log"):
        ax.set_yscale("log")
    if spec.get("logx"):
        ax.set_xscale("log")
    ax.grid(True, axis="both" if kind == "line" else "y", alpha=0.3)


def render(spec, out_dir):
    panels = spec.get("panels") or []
    if panels:
        cols = max(1, spec.get("columns", 1))
        rows = math.ceil(len(panels) / cols)
        w, h = spec.get("width") or 6.0 * cols, spec.get("height") or 4.0 * rows
        fig, axes = plt.subplots(rows, cols, figsize=(w, h), dpi=100, squeeze=False)
        for k, p in enumerate(panels):
            draw(axes[k // cols][k % cols], p)
        for k in range(len(panels), rows * cols):
            axes[k // cols][k % cols].set_visible(False)
        if spec.get("title"):
            fig.suptitle(spec["title"])
    else:
        aw, ah = auto_size(spec)
        fig, ax = plt.subplots(figsize=(spec.get("width") or aw, spec.get("height") or ah), dpi=100)
        draw(ax, spec)
    fig.tight_layout()
    path = os.path.join(out_dir, spec["file"])
    tmp = path + ".tmp.png"
    fig.savefig(tmp)
    plt.close(fig)
    os.replace(tmp, path)  # atomic, like every amr output


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        figures = json.load(f)
    os.makedirs(sys.argv[2], exist_ok=True)
    for spec in figures:
        render(spec, sys.argv[2])


if __name__ == "__main__":
    main()
