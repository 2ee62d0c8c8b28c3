#!/usr/bin/python3
"""mrac_dr's adapted gains k1, k2, phi over time against the ideal gains of the plant before
and after the payload step (docs/mrac_dr.md): one column per joint, one row per gain.

    /usr/bin/python3 tools/plot_gains.py adapt_payload_summary.json --out FILE.png

The JSON is mrac-experiment --scenario adapt_payload's: "ideal_before", "ideal_after" (per
joint {"k1", "k2", "phi"}), "payload_time_s" and "runs" (each with its "csv" in the format of
tools/plot_runs.py). Only the fast runs are drawn. Needs Debian's python3-matplotlib.
"""
import csv

from plot_summary import open_summary

JOINTS = 4
GAINS = (("k1", "k1 [V/deg]"), ("k2", "k2 [V s/deg]"), ("phi", "phi [V/deg]"))


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {key: [float(r[key]) for r in rows] for key in rows[0].keys()}


def main():
    args, summary, plt = open_summary(__doc__.splitlines()[0])

    step = summary["payload_time_s"]
    fig, axes = plt.subplots(3, JOINTS, figsize=(15, 8), sharex=True)
    for run in summary["runs"]:
        if run["speed"] != "fast":
            continue
        data = load(run["csv"])
        for row, (gain, _) in enumerate(GAINS):
            for j in range(JOINTS):
                axes[row][j].plot(data["t_s"], data[f"{gain}_{j + 1}"], linewidth=1,
                                  label=run["variant"])
    for row, (gain, label) in enumerate(GAINS):
        for j in range(JOINTS):
            ax = axes[row][j]
            before = summary["ideal_before"][j][gain]
            after = summary["ideal_after"][j][gain]
            ax.plot([0, step], [before, before], "k--", linewidth=1.5, label="ideal (plant)")
            ax.plot([step, 40], [after, after], "k--", linewidth=1.5)
            ax.axvline(step, color="grey", linestyle=":", linewidth=1)
            ax.grid(alpha=0.3)
            if row == 0:
                ax.set_title(f"joint {j + 1}")
            if j == 0:
                ax.set_ylabel(label)
            if row == 2:
                ax.set_xlabel("t [s]")
    axes[0][0].legend(fontsize=7)
    fig.suptitle("mrac_dr gains, fast run, +0.5 kg at t = 20 s; dashed: ideal gains of the "
                 "linearised plant (g_s left to the observer)")
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)


if __name__ == "__main__":
    main()
