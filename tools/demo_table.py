#!/usr/bin/env python3
"""Prints the RMS table of the distributed runs beside the in-process experiment and the paper.

usage: demo_table.py EXPERIMENT_JSON RUN_JSON [RUN_JSON ...]
Each RUN_JSON is an `mrac-report --json` file (one law and speed each). Standard library only.
"""
import json
import sys

PAPER = {  # Tables 2 and 3 of the paper, deg
    ("pid", "slow"): [0.6125, 0.4219, 0.5584, 0.5470],
    ("tde_ntsm", "slow"): [0.3408, 0.1695, 0.2592, 0.5023],
    ("mrac", "slow"): [0.1960, 0.1458, 0.1701, 0.1687],
    ("pid", "fast"): [1.2380, 0.8374, 1.1138, 0.9630],
    ("tde_ntsm", "fast"): [0.9515, 0.4391, 0.5598, 0.9557],
    ("mrac", "fast"): [0.3156, 0.1448, 0.2724, 0.2321],
}
LAWS = ["pid", "tde_ntsm", "mrac", "mrac_dr"]


def fmt(values):
    return " ".join(f"{v:7.4f}" for v in values) if values else "   (none)" + " " * 23


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(sys.argv[1]) as f:
        experiment = {(r["law"], r["speed"]): r["rms_deg"] for r in json.load(f)["runs"]}
    distributed = {}
    for path in sys.argv[2:]:
        with open(path) as f:
            for r in json.load(f)["runs"]:
                distributed[(r["law"], r["speed"])] = r["rms_deg"]
    worst = 0.0
    for speed, title in (("slow", "T = 20 s (Table 2)"), ("fast", "T = 10 s (Table 3)")):
        print(f"\nRMS tracking error over t > 2 s, deg, joints 1-4, {title}")
        print(f"{'law':9} {'distributed (lock-step)':32} {'in-process':32} {'paper':32}")
        for law in LAWS:
            d = distributed.get((law, speed))
            e = experiment.get((law, speed))
            p = PAPER.get((law, speed))
            print(f"{law:9} {fmt(d):32} {fmt(e):32} {fmt(p):32}")
            if d and e:
                worst = max(worst, max(abs(a - b) / max(b, 1e-12) for a, b in zip(d, e)))
    print(f"\nlargest relative difference distributed vs in-process: {100 * worst:.4f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
