#!/usr/bin/env python3
"""Turns an mrac-record recording into CSV files that PlotJuggler's CSV loader plots as they
are, and a copy of deploy/plotjuggler/mrac_recording.xml that loads them (docs/operations.md).

usage: plotjuggler_csv.py RECORDING_DIR [--out DIR] [--layout FILE]

The recorder writes the four joints of a keyed topic into one file; PlotJuggler draws a file's
column as one series, so each keyed topic (JointState, JointSetpoint, JointCommand,
ControllerStatus) is split into <Topic>_joint<N>.csv, N = 1..4. Every file gets a first column
time_s (receive_ns in seconds, PlotJuggler's time axis). Standard library only."""
import argparse
import csv
import os
import sys
import xml.etree.ElementTree as ET

KEYED = ("JointState", "JointSetpoint", "JointCommand", "ControllerStatus")
JOINTS = (1, 2, 3, 4)
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fail(message):
    print(f"plotjuggler_csv.py: {message}", file=sys.stderr)
    sys.exit(1)


def read_recording(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or "receive_ns" not in rows[0]:
        fail(f"{path}: no receive_ns column in its header (not an mrac-record CSV file)")
    return rows[0], rows[1:]


def write(path, header, rows, time_column):
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["time_s"] + header)
        for row in rows:
            if len(row) != len(header):
                continue  # a partial last row (a SIGKILLed recorder): PlotJuggler would stop
            out.writerow([f"{int(row[time_column]) * 1e-9:.9f}"] + row)


def convert(recording, out_dir):
    """Writes the PlotJuggler files; returns their names."""
    topics = sorted(n[:-4] for n in os.listdir(recording) if n.endswith(".csv"))
    if not topics:
        fail(f"{recording}: no <Topic>.csv files (is it an mrac-record --out folder?)")
    os.makedirs(out_dir, exist_ok=True)
    written = []
    for topic in topics:
        header, rows = read_recording(os.path.join(recording, topic + ".csv"))
        time_column = header.index("receive_ns")
        if topic in KEYED:
            joint_column = header.index("joint_id")
            for joint in JOINTS:
                name = f"{topic}_joint{joint}.csv"
                mine = [r for r in rows if len(r) > joint_column and r[joint_column] == str(joint)]
                write(os.path.join(out_dir, name), header, mine, time_column)
                written.append(name)
        else:
            write(os.path.join(out_dir, topic + ".csv"), header, rows, time_column)
            written.append(topic + ".csv")
    return written


def localise_layout(layout, out_dir):
    """The layout with each data file's path made absolute in out_dir."""
    tree = ET.parse(layout)
    for info in tree.getroot().iter("fileInfo"):
        path = os.path.join(out_dir, info.get("filename"))
        if not os.path.exists(path):
            fail(f"{layout}: names {info.get('filename')}, which the recording does not give")
        info.set("filename", os.path.abspath(path))
    target = os.path.join(out_dir, "layout.xml")
    tree.write(target, encoding="UTF-8", xml_declaration=True)
    return target


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("recording", help="an mrac-record --out folder (e.g. out/run/recording)")
    parser.add_argument("--out", help="output folder (default: RECORDING_DIR/plotjuggler)")
    parser.add_argument("--layout", default=os.path.join(ROOT, "deploy/plotjuggler/mrac_recording.xml"))
    args = parser.parse_args()
    if not os.path.isdir(args.recording):
        fail(f"{args.recording}: no such folder")
    out_dir = args.out or os.path.join(args.recording, "plotjuggler")
    written = convert(args.recording, out_dir)
    layout = localise_layout(args.layout, out_dir)
    print(f"{len(written)} files in {out_dir}; open them with: plotjuggler --layout {layout}")


if __name__ == "__main__":
    main()
