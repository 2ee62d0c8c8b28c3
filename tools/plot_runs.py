#!/usr/bin/python3
"""Figures like the paper's Figs. 3 and 4: tracking error (top row) and control input (bottom
row) of joints 1-4, every run overlaid.

    /usr/bin/python3 tools/plot_runs.py --title TEXT --out FILE.png CSV [CSV ...]

Each CSV is one run in the format of mrac-experiment and mrac-report (t_s, theta_d_deg_1..4,
theta_deg_1..4, e_deg_1..4, u_v_1..4, k1_1..4, k2_1..4, phi_1..4, d_1..4). The legend label of
a run is its file name without the folder and ".csv". Needs Debian's python3-matplotlib.
"""
import argparse
import csv
import os
import sys

JOINTS = 4


def load_run(path):
    """Returns (t, errors per joint, commands per joint) of one CSV."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, [])
        wanted = ["t_s"] + [f"e_deg_{j}" for j in range(1, JOINTS + 1)] + [
            f"u_v_{j}" for j in range(1, JOINTS + 1)]
        missing = [c for c in wanted if c not in header]
        if missing:
            raise ValueError(f"{path}: missing columns {', '.join(missing)}")
        index = [header.index(c) for c in wanted]
        columns = [[] for _ in wanted]
        for row in reader:
            for column, i in zip(columns, index):
                column.append(float(row[i]))
    return columns[0], columns[1:1 + JOINTS], columns[1 + JOINTS:]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--title", required=True, help="figure title")
    parser.add_argument("--out", required=True, help="PNG file to write")
    parser.add_argument("csv", nargs="+", help="run CSV files")
    args = parser.parse_args()

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, JOINTS, figsize=(16, 7), sharex=True)
    for path in args.csv:
        label = os.path.splitext(os.path.basename(path))[0]
        t, e, u = load_run(path)
        for j in range(JOINTS):
            axes[0][j].plot(t, e[j], linewidth=0.8, label=label)
            axes[1][j].plot(t, u[j], linewidth=0.8, label=label)
    for j in range(JOINTS):
        axes[0][j].set_title(f"joint {j + 1}: tracking error")
        axes[0][j].set_ylabel("e = θ − θd [deg]")
        axes[1][j].set_title(f"joint {j + 1}: control input")
        axes[1][j].set_ylabel("u [V]")
        axes[1][j].set_xlabel("t [s]")
        for row in range(2):
            axes[row][j].grid(True, linewidth=0.3)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 6), frameon=False)
    fig.suptitle(args.title)
    fig.tight_layout(rect=(0, 0.05, 1, 0.96))
    fig.savefig(args.out, dpi=110)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (OSError, ValueError) as error:
        print(f"plot_runs.py: {error}", file=sys.stderr)
        sys.exit(1)
