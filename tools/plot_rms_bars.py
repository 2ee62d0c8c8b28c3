#!/usr/bin/python3
"""Grouped bar chart of the RMS tracking errors: per law and joint, our run beside the paper's
Tables 2 and 3, one panel per speed (docs/experiment.md).

    /usr/bin/python3 tools/plot_rms_bars.py SUMMARY.json --out FILE.png

SUMMARY.json is mrac-experiment's summary ("runs" and "paper": {"table2", "table3"}). Solid bars
are ours, hatched bars the paper's (for the laws it has). Needs Debian's python3-matplotlib.
"""
import sys

from plot_summary import open_summary

JOINTS = 4


def main():
    args, summary, plt = open_summary(__doc__.splitlines()[0])

    paper = summary.get("paper", {})
    laws = []
    for run in summary["runs"]:
        if run["law"] not in laws:
            laws.append(run["law"])
    ours = {(r["law"], r["speed"]): r["rms_deg"] for r in summary["runs"]}
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.8), sharey=True)
    for ax, (speed, table, title) in zip(
        axes, (("slow", "table2", "slow, T = 20 s (Table 2)"),
               ("fast", "table3", "fast, T = 10 s (Table 3)"))):
        group = len(laws) * 2 + 1
        for k, law in enumerate(laws):
            colour = colours[k % len(colours)]
            values = ours.get((law, speed))
            theirs = paper.get(table, {}).get(law)
            xs = [j * group + 2 * k for j in range(JOINTS)]
            if values:
                ax.bar(xs, values, width=1.0, color=colour, label=f"{law} (ours)")
            if theirs:
                ax.bar([x + 1 for x in xs], theirs, width=1.0, color="white", edgecolor=colour,
                       hatch="//", label=f"{law} (paper)")
        ax.set_xticks([j * group + len(laws) - 0.5 for j in range(JOINTS)])
        ax.set_xticklabels([f"joint {j + 1}" for j in range(JOINTS)])
        ax.set_yscale("log")
        ax.set_title(title)
        ax.grid(axis="y", which="both", alpha=0.3)
    axes[0].set_ylabel("RMS tracking error [deg]")
    axes[1].legend(fontsize=7, ncol=2, loc="upper right")
    fig.suptitle(f"{summary.get('scenario', '')}: {summary.get('robot', '')}")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
