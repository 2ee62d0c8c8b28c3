#!/usr/bin/python3
"""Figures like the paper's Figs. 3 and 4: tracking error (top row) and control input (bottom
row) of joints 1-4, every run overlaid, and a third row with MRAC-DR's error (else the best law's) at
its own scale.

    /usr/bin/python3 tools/plot_runs.py --title TEXT --out FILE.png [--format png|pdf|svg]
        [--mark-s 20] [--clip-deg 5] [--rms-from-s 2] CSV [CSV ...]

Each CSV is one run in the format of mrac-experiment and mrac-report (t_s, theta_d_deg_1..4,
theta_deg_1..4, e_deg_1..4, u_v_1..4, ...). A run's label is its law's name (found in the file
name: pid_zn, pid, tde_ntsm, mrac_dr, mrac) with its RMS error per joint over t > --rms-from-s
(2 s, as mrac-experiment). Colours are the Okabe-Ito colour-blind-safe palette, one per law.
An error beyond --clip-deg (default: 5x the median RMS of the panel, at least 0.5 deg) is clipped at the panel's
edge and marked with a triangle, so that a law that runs away does not flatten the others.
--mark-s draws a dashed line at that time (the payload step). Needs python3-matplotlib.
"""
import argparse
import csv
import math
import os
import sys

JOINTS = 4
# (token in the file name, label), longest tokens first so that "mrac_dr" wins over "mrac".
LAWS = [("pid_zn", "PID (ZN, ours)"), ("tde_ntsm", "TDE-NTSM"), ("mrac_dr", "MRAC-DR"),
        ("mrac", "MRAC (paper)"), ("pid", "PID (Table 1)")]
# Okabe & Ito (2008): distinguishable with every common colour-vision deficiency.
COLOURS = {"pid_zn": "#E69F00", "pid": "#56B4E9", "tde_ntsm": "#CC79A7", "mrac": "#0072B2",
           "mrac_dr": "#D55E00"}
FALLBACK = ["#009E73", "#F0E442", "#000000"]


def law_of(path):
    """(token, label) of the law in the file name, or (stem, stem)."""
    stem = os.path.splitext(os.path.basename(path))[0]
    parts = "_" + stem + "_"
    for token, label in LAWS:
        if f"_{token}_" in parts:
            return token, label + stem.split(token, 1)[1].replace("_slow", "").replace(
                "_fast", "").replace("_", " ")
    return stem, stem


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
    if not columns[0]:
        raise ValueError(f"{path}: no rows")
    return columns[0], columns[1:1 + JOINTS], columns[1 + JOINTS:]


def rms(t, e, from_s):
    values = [x for ti, x in zip(t, e) if ti > from_s and math.isfinite(x)]
    return math.sqrt(sum(x * x for x in values) / len(values)) if values else float("nan")


def plot_clipped(axis, t, e, limit, colour, label):
    """Plots e clipped to ±limit; the first sample beyond it gets a triangle at the edge."""
    clipped = [max(-limit, min(limit, x)) for x in e]
    axis.plot(t, clipped, linewidth=0.8, color=colour, label=label)
    beyond = next((i for i, x in enumerate(e) if abs(x) > limit), None)
    if beyond is not None:
        edge = limit if e[beyond] > 0 else -limit
        axis.plot([t[beyond]], [edge], marker="^" if edge > 0 else "v", color=colour,
                  markersize=8, clip_on=False)
        peak = max(e, key=abs)
        axis.annotate(f"clipped, max {peak:+.3g}°", (t[beyond], edge), fontsize=7, color=colour,
                      xytext=(4, -10 if edge > 0 else 4), textcoords="offset points")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--title", required=True, help="figure title")
    parser.add_argument("--out", required=True, help="file to write")
    parser.add_argument("--format", choices=["png", "pdf", "svg"],
                        help="file format (default: from --out's extension, else png)")
    parser.add_argument("--mark-s", type=float, help="draw a dashed line at this time [s]")
    parser.add_argument("--clip-deg", type=float, help="clip errors beyond this [deg]")
    parser.add_argument("--rms-from-s", type=float, default=2.0, help="RMS over t > this [s]")
    parser.add_argument("csv", nargs="+", help="run CSV files")
    args = parser.parse_args()
    fmt = args.format or os.path.splitext(args.out)[1].lstrip(".").lower() or "png"
    if fmt not in ("png", "pdf", "svg"):
        raise ValueError(f"--out {args.out}: unknown format '{fmt}' (png, pdf or svg)")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = []
    for path in args.csv:
        token, label = law_of(path)
        t, e, u = load_run(path)
        runs.append((token, label, t, e, u, [rms(t, e[j], args.rms_from_s) for j in range(JOINTS)]))
    fallback = iter(FALLBACK * 4)
    colours = {r[0]: COLOURS.get(r[0]) or next(fallback) for r in runs}
    # The third row: mrac_dr (else the law with the smallest mean RMS) alone at its own scale.
    best = next((r for r in runs if r[0] == "mrac_dr"), None) or min(
        runs, key=lambda r: sum(x for x in r[5] if math.isfinite(x)))

    fig, axes = plt.subplots(3, JOINTS, figsize=(16, 9.5), sharex=True)
    for j in range(JOINTS):
        finite = [r[5][j] for r in runs if math.isfinite(r[5][j])]
        # 5x the median RMS: a run-away law is clipped, the others keep their scale.
        limit = args.clip_deg or (max(0.5, 5.0 * sorted(finite)[len(finite) // 2]) if finite
                                  else 10.0)
        for token, label, t, e, u, r in runs:
            plot_clipped(axes[0][j], t, e[j], limit, colours[token], f"{label}: {r[j]:.3f}°")
            axes[1][j].plot(t, u[j], linewidth=0.8, color=colours[token])
        token, label, t, e, _, r = best
        axes[2][j].plot(t, e[j], linewidth=0.8, color=colours[token], label=f"{label}: {r[j]:.4f}°")
        axes[0][j].set_title(f"joint {j + 1}: tracking error (RMS in legend)")
        axes[0][j].set_ylabel("e = θ − θd [deg]")
        axes[0][j].legend(fontsize=7, loc="upper right")
        axes[1][j].set_title(f"joint {j + 1}: control input")
        axes[1][j].set_ylabel("u [V]")
        axes[2][j].set_title(f"joint {j + 1}: {label} alone, own scale")
        axes[2][j].set_ylabel("e [deg]")
        axes[2][j].legend(fontsize=7, loc="upper right")
        axes[2][j].set_xlabel("t [s]")
        for row in range(3):
            axes[row][j].grid(True, linewidth=0.3)
            if args.mark_s is not None:
                axes[row][j].axvline(args.mark_s, color="black", linestyle="--", linewidth=0.8)
    if args.mark_s is not None:
        axes[0][0].annotate(f"t = {args.mark_s:g} s", (args.mark_s, 0), fontsize=7,
                            xytext=(3, 3), textcoords="offset points")
    fig.suptitle(args.title)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(args.out, dpi=110, format=fmt)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (OSError, ValueError) as error:
        print(f"plot_runs.py: {error}", file=sys.stderr)
        sys.exit(1)
