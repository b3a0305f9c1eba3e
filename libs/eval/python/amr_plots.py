#!/usr/bin/python3
"""The plotting layer of amr reports: renders figures described in a JSON file to PNG with matplotlib.
Usage: amr_plots.py FIGURES.json OUT_DIR
FIGURES.json: [{"kind": "box"|"line"|"bar"|"grouped_bar", "file", "title", "xlabel", "ylabel", "log",
                "categories": [...] (grouped_bar), "series": [{"label", "x": [...], "y": [...]}]}]"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = plt.get_cmap("tab10").colors


def draw(fig_spec, out_dir):
    series = fig_spec["series"]
    kind = fig_spec["kind"]
    if kind == "grouped_bar":
        width = max(6.4, min(14.0, 2.0 + 0.35 * len(series) * len(fig_spec["categories"])))
    else:
        width = max(6.4, min(14.0, 1.0 + 0.9 * len(series))) if kind != "line" else 8.0
    fig, ax = plt.subplots(figsize=(width, 4.2), dpi=100)
    labels = [s["label"] for s in series]
    if fig_spec["kind"] == "box":
        bp = ax.boxplot([s["y"] for s in series], patch_artist=True, showmeans=True)
        for i, patch in enumerate(bp["boxes"]):
            patch.set_facecolor(COLORS[i % len(COLORS)])
            patch.set_edgecolor("black")
        for median in bp["medians"]:
            median.set_color("black")
        ax.set_xticks(range(1, len(series) + 1), labels, rotation=20, ha="right")
    elif kind == "grouped_bar":
        cats = fig_spec["categories"]
        w = 0.8 / max(1, len(series))
        for i, s in enumerate(series):
            xs = [c + (i - (len(series) - 1) / 2) * w for c in range(len(cats))]
            ys = [float("nan") if v is None else v for v in s["y"]]
            ax.bar(xs, ys, width=w, color=COLORS[i % len(COLORS)], edgecolor="black", linewidth=0.5, label=s["label"])
        ax.set_xticks(range(len(cats)), cats)
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=min(3, len(series)), frameon=False)
    elif kind == "bar":
        ax.bar(range(len(series)), [s["y"][0] for s in series], color=[COLORS[i % len(COLORS)] for i in range(len(series))],
               edgecolor="black")
        ax.set_xticks(range(len(series)), labels, rotation=20, ha="right")
    else:
        for i, s in enumerate(series):
            ax.plot(s["x"], s["y"], color=COLORS[i % len(COLORS)], linewidth=1.5, label=s["label"])
        ax.legend(fontsize=8, loc="best")
    ax.set_title(fig_spec["title"])
    ax.set_xlabel(fig_spec.get("xlabel", ""))
    ax.set_ylabel(fig_spec.get("ylabel", ""))
    if fig_spec.get("log"):
        ax.set_yscale("log")
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    path = os.path.join(out_dir, fig_spec["file"])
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
        draw(spec, sys.argv[2])


if __name__ == "__main__":
    main()
