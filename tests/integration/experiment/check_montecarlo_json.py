#!/usr/bin/python3
"""Checks mrac-experiment --scenario montecarlo's JSON against its documented shape (docs/experiment.md):
{"scenario": "montecarlo", "plants": N, "seed": S, "summary": {law: {speed: {"median_deg": [4],
"p90_deg": [4], "max_deg": [4], "diverged": n}}}, "plants_detail": [...]}, every number finite.

    /usr/bin/python3 check_montecarlo_json.py FILE.json N S

Prints each problem and exits 1 when there is one.
"""
import json
import math
import sys

LAWS = ("mrac_dr", "pid_zn", "pid", "tde_ntsm", "mrac")
SPEEDS = ("slow", "fast")


def main():
    path, plants, seed = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    with open(path) as f:
        data = json.load(f)
    problems = []

    def expect(ok, what):
        if not ok:
            problems.append(what)

    expect(data.get("scenario") == "montecarlo", "scenario is not 'montecarlo'")
    expect(data.get("plants") == plants, f"plants is {data.get('plants')}, not {plants}")
    expect(data.get("seed") == seed, f"seed is {data.get('seed')}, not {seed}")
    summary = data.get("summary", {})
    expect(sorted(summary) == sorted(LAWS), f"summary laws {sorted(summary)}")
    for law in LAWS:
        for speed in SPEEDS:
            entry = summary.get(law, {}).get(speed)
            if entry is None:
                problems.append(f"summary.{law}.{speed} missing")
                continue
            for key in ("median_deg", "p90_deg", "max_deg"):
                values = entry.get(key)
                ok = (isinstance(values, list) and len(values) == 4
                      and all(isinstance(v, (int, float)) and math.isfinite(v) for v in values))
                expect(ok, f"summary.{law}.{speed}.{key} = {values} is not 4 finite numbers")
                if ok and key == "max_deg":
                    expect(all(m >= p for m, p in zip(values, entry["p90_deg"])),
                           f"summary.{law}.{speed}: max < p90")
            diverged = entry.get("diverged")
            expect(isinstance(diverged, int) and 0 <= diverged <= plants,
                   f"summary.{law}.{speed}.diverged = {diverged}")
    detail = data.get("plants_detail")
    expect(isinstance(detail, list) and len(detail) == plants,
           f"plants_detail has {len(detail) if isinstance(detail, list) else 'no'} entries")
    for p in detail or []:
        for law in LAWS:
            for speed in SPEEDS:
                run = p.get("runs", {}).get(law, {}).get(speed)
                if run is None:
                    problems.append(f"plant {p.get('index')}: runs.{law}.{speed} missing")
                elif run.get("ran"):
                    rms = run.get("rms_deg")
                    expect(len(rms) == 4 and all(v is not None and math.isfinite(v) for v in rms),
                           f"plant {p.get('index')}: {law} {speed} rms_deg {rms}")
    for problem in problems:
        print(problem)
    print(f"{path}: {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
