#!/usr/bin/env python3
"""Summarises a real-time run: loop latency and late commands (gateway), deadline misses
(controllers). usage: rt_summary.py OUT_DIR. Standard library only."""
import csv
import json
import sys


def main():
    out = sys.argv[1]
    with open(f"{out}/gateway_stats.json") as f:
        stats = json.load(f)
    lat = stats["latency_us"]
    jit = stats["jitter_us"]
    print(f"cycles {stats['cycles']}, late commands {stats['late_commands']}, "
          f"missed cycles {stats['missed_cycles']}")
    print(f"loop latency SYNC sent -> last RPDO sent, us: p50 {lat['p50']:.0f}  p90 {lat['p90']:.0f}"
          f"  p99 {lat['p99']:.0f}  p99.9 {lat['p999']:.0f}  max {lat['max']:.0f}")
    print(f"cycle start jitter, us: p50 {jit['p50']:.0f}  p99 {jit['p99']:.0f}  max {jit['max']:.0f}")
    last = {}
    try:
        with open(f"{out}/recording/ControllerStatus.csv") as f:
            for row in csv.DictReader(f):
                last[row["joint_id"]] = row
    except FileNotFoundError:
        pass
    for joint in sorted(last):
        row = last[joint]
        print(f"joint {joint}: JointState deadline misses {row['deadline_missed_events']} "
              f"(raw callbacks {row['deadline_missed_raw']}), held setpoints "
              f"{row['missing_setpoints']}, step max {int(row['step_time_max_ns']) / 1000:.1f} us")
    return 0


if __name__ == "__main__":
    sys.exit(main())
