"""What the summary figures share: `SCRIPT SUMMARY.json --out FILE` on the command line, the
JSON read, and matplotlib's pyplot on the file-only Agg backend. Imported by plot_gains.py,
plot_montecarlo.py and plot_rms_bars.py (which run from tools/, so this is on their path)."""
import argparse
import json


def open_summary(description):
    """Parses the command line; returns (args, the summary JSON, matplotlib.pyplot)."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("summary")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    with open(args.summary) as f:
        summary = json.load(f)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return args, summary, plt
