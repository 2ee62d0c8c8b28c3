#!/usr/bin/python3
"""Box plot of the Monte-Carlo's RMS tracking errors: per joint, one box per law, one panel per
speed (docs/experiment.md).

    /usr/bin/python3 tools/plot_montecarlo.py montecarlo_summary.json --out FILE.png

The JSON is mrac-experiment --scenario montecarlo's ("plants_detail"[i]["runs"][law][speed]
["rms_deg"]). Diverged runs are drawn too (their RMS is large); the legend gives their count.
Needs Debian's python3-matplotlib.
"""
from plot_summary import open_summary

JOINTS = 4
SPEEDS = (("slow", "slow, T = 20 s"), ("fast", "fast, T = 10 s"))


def main():
    args, summary, plt = open_summary(__doc__.splitlines()[0])

    laws = list(summary["summary"].keys())
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, axes = plt.subplots(1, 2, figsize=(13, 5), sharey=True)
    for ax, (speed, title) in zip(axes, SPEEDS):
        group = len(laws) + 1
        for k, law in enumerate(laws):
            data = []
            for j in range(JOINTS):
                values = [p["runs"][law][speed]["rms_deg"][j] for p in summary["plants_detail"]
                          if p["runs"][law][speed]["ran"]
                          and p["runs"][law][speed]["rms_deg"][j] is not None]
                data.append([max(v, 1e-4) for v in values] or [float("nan")])
            positions = [j * group + k for j in range(JOINTS)]
            box = ax.boxplot(data, positions=positions, widths=0.8, patch_artist=True,
                             whis=(10, 90), showfliers=True)
            for patch in box["boxes"]:
                patch.set_facecolor(colours[k % len(colours)])
                patch.set_alpha(0.6)
            diverged = summary["summary"][law][speed]["diverged"]
            ax.plot([], [], color=colours[k % len(colours)], linewidth=8, alpha=0.6,
                    label=f"{law} (diverged {diverged})")
        ax.set_xticks([j * group + (len(laws) - 1) / 2 for j in range(JOINTS)])
        ax.set_xticklabels([f"joint {j + 1}" for j in range(JOINTS)])
        ax.set_yscale("log")
        ax.axhline(10.0, color="grey", linestyle=":", linewidth=1)
        ax.set_title(title)
        ax.grid(axis="y", which="both", alpha=0.3)
        ax.legend(fontsize=8, loc="upper left")
    axes[0].set_ylabel("RMS tracking error over t > 2 s [deg] (whiskers 10-90 %)")
    fig.suptitle(f"montecarlo: {summary['plants']} arms, seed {summary['seed']}, mrac_dr "
                 f"{summary.get('mrac_dr_variant', '')}, "
                 f"{summary.get('commissioned_plants', '?')} commissioned")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
