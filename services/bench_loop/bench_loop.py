#!/usr/bin/env python3
"""mrac-bench-loop: the distributed loop in real time (sine, MRAC on all joints) at 100, 500
and 1000 Hz, measured from the samples, next to the raw IPC round trips of the same run
(docs/performance.md). Standard library only. Normally started through build/bin/mrac-bench-loop.

usage: mrac-bench-loop [--rate HZ] [--duration-s S] [--json FILE] [--out DIR] [--domain N]
                       [--set NAME=VALUE]... [--no-rt] [--priority P] [--service-args ARGS]
                       [--dds-profile FILE] [--no-baseline] [--baseline-s S]
                       [--secure NONE|SIGN|ENCRYPT [--pki DIR]]
"""
import argparse
import atexit
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import time

DEFAULT_RATES = (100, 500, 1000)
CLK_TCK = os.sysconf("SC_CLK_TCK")


def percentiles(values):
    v = sorted(values)
    if not v:
        return {"count": 0, "p50": 0, "p90": 0, "p99": 0, "p999": 0, "max": 0, "mean": 0}

    def at(q):
        return v[min(len(v) - 1, max(0, int(-(-q * len(v) // 1)) - 1))]

    return {"count": len(v), "p50": at(0.5), "p90": at(0.9), "p99": at(0.99),
            "p999": at(0.999), "max": v[-1], "mean": sum(v) / len(v)}


def proc_sample(pid):
    """(utime+stime seconds, VmHWM kB) of a process, or None once it is gone."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        cpu_s = (int(fields[11]) + int(fields[12])) / CLK_TCK
        hwm = 0
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    hwm = int(line.split()[1])
        return cpu_s, hwm
    except (OSError, IndexError, ValueError):
        return None


def thread_switches(pid):
    """{tid: (voluntary, nonvoluntary context switches, thread name)} of every thread of a
    process, from /proc/<pid>/task/*/status; {} once it is gone. A voluntary switch is the
    thread going to sleep (and so one wake-up later); a nonvoluntary one is a preemption."""
    threads = {}
    try:
        tids = os.listdir(f"/proc/{pid}/task")
    except OSError:
        return threads
    for tid in tids:
        vol = nonvol = None
        name = ""
        try:
            with open(f"/proc/{pid}/task/{tid}/status") as f:
                for line in f:
                    if line.startswith("Name:"):
                        name = line.split(":", 1)[1].strip()
                    elif line.startswith("voluntary_ctxt_switches:"):
                        vol = int(line.split()[1])
                    elif line.startswith("nonvoluntary_ctxt_switches:"):
                        nonvol = int(line.split()[1])
        except (OSError, IndexError, ValueError):
            continue
        if vol is not None and nonvol is not None:
            threads[int(tid)] = (vol, nonvol, name)
    return threads


def wakeups(first, last, rate):
    """Per process: context switches per control cycle between the first and the last steady
    sample, summed over its threads (a thread that started late counts from its first sample),
    and the busiest threads. first/last: {pid: (time_s, {tid: (vol, nonvol, name)})}."""
    result = {}
    for pid, (t1, threads1) in last.items():
        t0, threads0 = first[pid]
        cycles = rate * (t1 - t0)
        if cycles < rate:
            continue
        per_thread = []
        for tid, (v1, n1, name) in threads1.items():
            v0, n0, _ = threads0.get(tid, (v1, n1, name))
            per_thread.append((v1 - v0, n1 - n0, tid, name))
        vol = sum(t[0] for t in per_thread)
        nonvol = sum(t[1] for t in per_thread)
        per_thread.sort(key=lambda t: t[0] + t[1], reverse=True)
        result[pid] = {
            "wakeups_per_cycle": round((vol + nonvol) / cycles, 2),
            "voluntary_per_cycle": round(vol / cycles, 2),
            "nonvoluntary_per_cycle": round(nonvol / cycles, 2),
            "threads": len(threads1),
            "busiest_threads_per_cycle": [round((v + n) / cycles, 2) for v, n, _, _ in per_thread[:4]],
        }
    return result


def children_of(ppid):
    kids = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
            if int(fields[1]) == ppid:
                kids.append(int(entry))
        except (OSError, IndexError, ValueError):
            pass
    return kids


def run_baseline(args, rate):
    count = max(500, min(10000, int(rate * args.baseline_s)))
    out = os.path.join(args.out, f"rate{rate}", "baseline.json")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    base = [os.path.join(args.bin, "mrac-ipc-baseline"), "--root", args.root,
            "--domain", str(args.domain + 1), "--rate", str(rate), "--count", str(count),
            "--log-level", "warn"]
    if args.dds_profile:
        base += ["--dds-profile", os.path.abspath(args.dds_profile)]
    base += security_args(args)
    cmd = base + ["--json", out]
    # Unpinned: the scheduler may put both on one CPU, the fastest case (the limit). Pinned
    # to CPUs 0 and 1, as the bus side and the controllers are, for reference.
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        result = json.load(f)
    cross = out.replace(".json", "_cross_cpu.json")
    subprocess.run(base + ["--json", cross, "--transport", "uds", "--ping-cpu", "0", "--pong-cpu", "1"],
                   check=True, stdout=subprocess.DEVNULL)
    with open(cross) as f:
        result["uds_cross_cpu_rtt_us"] = json.load(f)["uds_rtt_us"]
    return result


def security_args(args):
    """--secure: every participant (the system's and the baseline's) secured with the same
    rtps protection (docs/security.md); the baseline's ping and pong are the role bench."""
    return ["--secure", args.pki, "--protection", args.secure] if args.secure else []


def make_pki(args):
    make = os.path.join(args.root, "deploy/security/make-pki")
    done = subprocess.run([make, args.pki], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                          text=True)
    if done.returncode != 0:
        sys.exit(f"mrac-bench-loop: --secure: make-pki {args.pki} failed: {done.stderr.strip()}")


def launch_variant(args, out):
    """The launch file, with --dds-profile / --service-args added to every process and
    `priority:` set when asked; the file itself when nothing is changed."""
    if not (args.dds_profile or args.service_args or args.priority):
        return args.launch
    profile = ["--dds-profile", os.path.abspath(args.dds_profile)] if args.dds_profile else []
    service_args = args.service_args.split() if args.service_args else []
    lines = []
    exec_name = ""
    with open(args.launch) as f:
        for line in f:
            if line.startswith("    exec: "):
                exec_name = line.split(":", 1)[1].strip()
            # mrac-arm-sim has no DDS; mrac-record has no real-time options.
            these = ([] if exec_name == "mrac-arm-sim" else profile) + \
                ([] if exec_name == "mrac-record" else service_args)
            if these and '--root, "${root}",' in line:
                line = line.replace('--root, "${root}",',
                                    '--root, "${root}", ' + ", ".join(f'"{a}"' for a in these) + ",")
            lines.append(line)
            if args.priority and line.startswith("    exec: "):
                lines.append(f"    priority: {args.priority}\n")
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "launch_variant.yaml")
    with open(path, "w") as f:
        f.writelines(lines)
    return path


def run_system(args, rate, duration):
    out = os.path.join(args.out, f"rate{rate}")
    cmd = [os.path.join(args.bin, "mrac-launch"), launch_variant(args, out), "--root", args.root,
           "--rate", str(rate), "--duration-s", str(duration), "--law", "mrac",
           "--trajectory", args.trajectory, "--domain", str(args.domain), "--out", out,
           "--log-level", "warn"]
    for s in args.set:
        cmd += ["--set", s]
    if args.secure:
        cmd += ["--secure", args.pki, "--protection", args.secure]
    if args.no_rt:
        cmd.append("--no-rt")
    launcher = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    first, last, hwm = {}, {}, {}
    first_sw, last_sw = {}, {}
    start = time.monotonic()
    while launcher.poll() is None:
        now = time.monotonic()
        steady = now - start >= args.warmup_s
        for pid in children_of(launcher.pid):
            s = proc_sample(pid)
            if s is None:
                continue
            hwm[pid] = max(hwm.get(pid, 0), s[1])
            if steady:
                first.setdefault(pid, (now, s[0]))
                last[pid] = (now, s[0])
                # Switches only while the cycles surely run (start-up takes a few seconds, the
                # trajectory `duration` seconds), so that they can be divided by cycles.
                threads = thread_switches(pid) if now - start <= duration else {}
                if threads:
                    first_sw.setdefault(pid, (now, threads))
                    last_sw[pid] = (now, threads)
        time.sleep(0.5)
    with open(os.path.join(out, "launch_summary.json")) as f:
        summary = json.load(f)
    names = {}
    for p in summary["processes"]:
        for pid in p["pids"]:
            names[pid] = p["name"]
    cpu, rss = {}, {}
    wake = {names.get(pid, str(pid)): w for pid, w in wakeups(first_sw, last_sw, rate).items()}
    for pid, (t1, c1) in last.items():
        t0, c0 = first[pid]
        name = names.get(pid, str(pid))
        if t1 - t0 > 1.0:
            cpu[name] = round(100.0 * (c1 - c0) / (t1 - t0), 2)
        rss[name] = hwm.get(pid, 0)
    return out, summary, cpu, rss, wake


def read_csv(path):
    try:
        with open(path) as f:
            return list(csv.DictReader(f))
    except FileNotFoundError:
        return []


def hops(out):
    """Per-sample hops in us from the recorded stamps (CLOCK_REALTIME, one host)."""
    states = read_csv(os.path.join(out, "recording", "JointState.csv"))
    commands = read_csv(os.path.join(out, "recording", "JointCommand.csv"))
    published = {}
    sync_to_publish = []
    for r in states:
        published[(r["joint_id"], r["seq"])] = int(r["stamp_ns"])
        sync_to_publish.append((int(r["stamp_ns"]) - int(r["sync_stamp_ns"])) / 1000)
    state_transit, compute = [], []
    for r in commands:
        recv = int(r["state_received_ns"])
        compute.append((int(r["stamp_ns"]) - recv) / 1000)
        pub = published.get((r["joint_id"], r["seq"]))
        if pub is not None:
            state_transit.append((recv - pub) / 1000)
    return {
        "sync_to_state_publish": percentiles(sync_to_publish),
        "state_publish_to_controller_receive": percentiles(state_transit),
        "controller_receive_to_publish": percentiles(compute),
    }, len(states), len(commands)


STALL_MS = 5.0


def stalls(out, rate):
    """The cycles whose start came more than STALL_MS late (a guest stall on this VM), from the
    SYNC stamps of joint 1's JointState, each with what happened around it: the late commands
    and TPDO gaps that GatewayStatus (about 10 Hz, cumulative per drive) counted from its sample
    before the stall to its first sample 3 periods after it. Returns (stalls, late commands
    counted in those windows); overlapping windows are counted once."""
    period_ns = 1e9 / rate
    syncs = sorted((int(r["seq"]), int(r["sync_stamp_ns"]))
                   for r in read_csv(os.path.join(out, "recording", "JointState.csv"))
                   if r["joint_id"] == "1")
    status = []
    for r in read_csv(os.path.join(out, "recording", "GatewayStatus.csv")):
        late = sum(int(r[f"drives_{i}_late_commands"]) for i in range(4))
        gaps = sum(int(r[f"drives_{i}_tpdo_gaps"]) for i in range(4))
        status.append((int(r["stamp_ns"]), late, gaps))
    status.sort()
    found, attributed, counted_until = [], 0, -1
    for (_, before), (seq, start) in zip(syncs, syncs[1:]):
        late_ms = (start - before - period_ns) / 1e6
        if late_ms <= STALL_MS:
            continue
        lo = next((s for s in reversed(status) if s[0] < start), None)
        hi = next((s for s in status if s[0] >= start + 3 * period_ns), None)
        late = gaps = 0
        if lo and hi:
            late, gaps = hi[1] - lo[1], hi[2] - lo[2]
            if lo[0] >= counted_until:
                attributed += late
                counted_until = hi[0]
        found.append({"seq": seq, "start_late_ms": round(late_ms, 2),
                      "late_commands_around": late, "tpdo_gaps_around": gaps})
    return found, attributed


def can_datagrams(out, cycles):
    """CAN-ETH datagrams and frames per cycle each way, from the arm simulator's summary line
    (its counts since it started, bring-up included, divided by the gateway's cycles)."""
    counts = {}
    try:
        with open(os.path.join(out, "logs", "arm_sim.log")) as f:
            for line in f:
                if "mrac-arm-sim summary:" in line:
                    for item in line.split("summary:", 1)[1].split():
                        key, _, value = item.partition("=")
                        if value.isdigit():
                            counts[key] = int(value)
    except OSError:
        return {}
    if not counts or cycles <= 0:
        return {}
    per = lambda key: round(counts.get(key, 0) / cycles, 3)
    return {"gateway_to_sim": {"datagrams": per("datagrams_in"), "frames": per("frames_in")},
            "sim_to_gateway": {"datagrams": per("datagrams_out"), "frames": per("frames_out")}}


def deadline_misses(out):
    last = {}
    for r in read_csv(os.path.join(out, "recording", "ControllerStatus.csv")):
        last[r["joint_id"]] = r
    return {f"joint{j}": {"debounced": int(r["deadline_missed_events"]),
                          "raw": int(r["deadline_missed_raw"]),
                          "held_setpoints": int(r["missing_setpoints"]),
                          "step_time_max_us": int(r["step_time_max_ns"]) / 1000}
            for j, r in sorted(last.items())}


def bench(args, rate, duration):
    baseline = {} if args.no_baseline else run_baseline(args, rate)
    load_before = os.getloadavg()
    out, summary, cpu, rss, wake = run_system(args, rate, duration)
    try:
        with open(os.path.join(out, "gateway_stats.json")) as f:
            gw = json.load(f)
    except FileNotFoundError:
        sys.exit(f"mrac-bench-loop: {rate} Hz: the run failed ({summary.get('end_reason')}; "
                 f"failed: {', '.join(summary.get('failed', []))}); logs in {out}/logs")
    hop, n_states, n_commands = hops(out)
    stall_cycles, late_in_stalls = stalls(out, rate)
    hop["controller_publish_to_gateway_receive"] = gw.get("command_transit_us", {})
    total = round(sum(cpu.values()), 2)
    result = {
        "rate_hz": rate, "duration_s": duration, "cycles": gw["cycles"],
        "late_commands": gw["late_commands"], "missed_cycles": gw["missed_cycles"],
        "late_fraction": gw["late_commands"] / max(1, 4 * gw["cycles"]),
        "stalls": stall_cycles,
        "late_commands_outside_stalls": max(0, gw["late_commands"] - late_in_stalls),
        "latency_us": gw["latency_us"], "hops_us": hop, "jitter_us": gw["jitter_us"],
        "gateway_cycle_cpu_us": gw["cycle_cpu_us"], "gateway_publish_cpu_us": gw["publish_cpu_us"],
        "deadline_missed": deadline_misses(out), "cpu_percent": cpu,
        "cpu_percent_total": total,
        "cpu_percent_total_without_recorder": round(total - cpu.get("recorder", 0.0), 2),
        "wakeups_per_cycle": {n: w["wakeups_per_cycle"] for n, w in wake.items()},
        "wakeups_per_cycle_total": round(sum(w["wakeups_per_cycle"] for w in wake.values()), 2),
        "wakeups": wake,
        "can_per_cycle": can_datagrams(out, gw["cycles"]),
        "load_average": {"before": [round(x, 2) for x in load_before],
                         "after": [round(x, 2) for x in os.getloadavg()]},
        "peak_rss_kb": rss, "recorded_samples": {"JointState": n_states, "JointCommand": n_commands},
        "launch_exit_code": summary.get("exit_code"), "end_reason": summary.get("end_reason"),
        "out_dir": out,
        "variant": {"no_rt": args.no_rt, "priority": args.priority,
                    "service_args": args.service_args, "dds_profile": args.dds_profile,
                    "secure": args.secure or "off"},
    }
    if baseline:
        result["baseline"] = {k: baseline[k] for k in ("uds_rtt_us", "dds_rtt_us", "dds_plain_rtt_us",
                                                       "uds_cross_cpu_rtt_us") if k in baseline}
        uds = baseline["uds_rtt_us"]["p50"]
        plain = baseline.get("dds_plain_rtt_us", baseline["dds_rtt_us"])["p50"]
        p50 = gw["latency_us"]["p50"]
        result["ratios"] = {
            "latency_p50_over_uds_plus_dds_p50": p50 / max(1e-9, uds + plain),
            "latency_p50_over_uds_plus_dds_loop_qos_p50": p50 / max(1e-9, uds + baseline["dds_rtt_us"]["p50"]),
            "latency_p50_over_two_uds_p50": p50 / max(1e-9, 2 * uds),
        }
    return result


def print_report(r):
    lat, jit = r["latency_us"], r["jitter_us"]
    print(f"== {r['rate_hz']} Hz, {r['duration_s']} s: {r['cycles']} cycles, late commands "
          f"{r['late_commands']} ({100 * r['late_fraction']:.3f}%), missed cycles {r['missed_cycles']}"
          f", DDS Security {r['variant']['secure']}")
    print(f"  SYNC -> last RPDO, us: p50 {lat['p50']:.0f}  p90 {lat['p90']:.0f}  p99 {lat['p99']:.0f}"
          f"  p99.9 {lat['p999']:.0f}  max {lat['max']:.0f}")
    for name, h in r["hops_us"].items():
        if h:
            print(f"  hop {name}, us: p50 {h['p50']:.0f}  p99 {h['p99']:.0f}  max {h['max']:.0f}")
    print(f"  cycle start jitter, us: p50 {jit['p50']:.0f}  p99 {jit['p99']:.0f}  max {jit['max']:.0f}")
    print(f"  cycles started > {STALL_MS:.0f} ms late (guest stalls): {len(r['stalls'])}; late "
          f"commands outside them {r['late_commands_outside_stalls']}")
    for st in r["stalls"][:10]:
        print(f"    cycle {st['seq']}: {st['start_late_ms']:.1f} ms late; around it "
              f"{st['late_commands_around']} late commands, {st['tpdo_gaps_around']} TPDO gaps")
    c, pc = r["gateway_cycle_cpu_us"], r["gateway_publish_cpu_us"]
    print(f"  gateway cycle CPU, us: p50 {c['p50']:.0f}  p99 {c['p99']:.0f} (DDS writes p50 "
          f"{pc['p50']:.0f}  p99 {pc['p99']:.0f})")
    for j, d in r["deadline_missed"].items():
        print(f"  {j}: deadline missed {d['debounced']} (raw {d['raw']}), held setpoints "
              f"{d['held_setpoints']}, step max {d['step_time_max_us']:.1f} us")
    print("  CPU % of one core: " + ", ".join(f"{k} {v:.1f}" for k, v in r["cpu_percent"].items())
          + f"; total {r['cpu_percent_total']:.1f} (without recorder "
          f"{r['cpu_percent_total_without_recorder']:.1f})")
    print("  peak RSS MB: " + ", ".join(f"{k} {v / 1024:.0f}" for k, v in r["peak_rss_kb"].items()))
    if "baseline" in r:
        b = r["baseline"]
        print("  baseline RTT, us: " + ", ".join(
            f"{k[:-7]} p50 {v['p50']:.0f} p99 {v['p99']:.0f}" for k, v in b.items()))
        q = r["ratios"]
        print(f"  latency p50 / (uds + dds p50) = {q['latency_p50_over_uds_plus_dds_p50']:.2f} "
              f"(target <= 1.5), / (2 x uds p50) = {q['latency_p50_over_two_uds_p50']:.2f}")
    if r.get("wakeups"):
        print("  wake-ups per cycle (voluntary + nonvoluntary switches, all threads): " + ", ".join(
            f"{k} {w['wakeups_per_cycle']:.1f}" for k, w in r["wakeups"].items())
              + f"; total {r['wakeups_per_cycle_total']:.1f}")
    can = r.get("can_per_cycle")
    if can:
        print("  CAN-ETH per cycle: " + ", ".join(
            f"{k.replace('_', ' ')} {v['datagrams']:.2f} datagrams ({v['frames']:.2f} frames)"
            for k, v in can.items()))
    la = r.get("load_average")
    if la:
        print(f"  load average before / after: {la['before'][0]:.2f} / {la['after'][0]:.2f}")
    for line in targets(r):
        print("  target " + line)


def targets(r):
    """The issue's targets that this run can check, each with 'met' or 'NOT met'."""
    lat, rate, total = r["latency_us"], r["rate_hz"], r["cpu_percent_total"]
    mark = lambda ok: "met" if ok else "NOT met"
    lines = []
    if rate == 100:
        lines.append(f"100 Hz CPU <= 8% of one core (stretch 5%): {total:.1f}%: {mark(total <= 8)}"
                     f" (stretch {mark(total <= 5)})")
        outside = r["late_commands_outside_stalls"]
        lines.append(f"100 Hz 0 late commands outside guest stalls: {outside} (all: "
                     f"{r['late_commands']}, in {len(r['stalls'])} cycles started > "
                     f"{STALL_MS:.0f} ms late): {mark(outside == 0)}")
    if rate == 1000:
        lines.append(f"1 kHz CPU <= 50% of one core: {total:.1f}%: {mark(total <= 50)}")
        lines.append(f"1 kHz SYNC -> last RPDO p99 < 500 us: {lat['p99']:.0f}: {mark(lat['p99'] < 500)}")
        lines.append(f"1 kHz late commands <= 1e-4: {r['late_fraction']:.1e}: "
                     f"{mark(r['late_fraction'] <= 1e-4)}")
    if "ratios" in r:
        q = r["ratios"]["latency_p50_over_uds_plus_dds_p50"]
        lines.append(f"median <= 1.5 x floor (uds + plain DDS p50): {q:.2f}: {mark(q <= 1.5)}")
    return lines


def markdown(results):
    """The performance table of docs/performance.md, one column per rate."""
    def row(name, f):
        return f"| {name} | " + " | ".join(f(r) for r in results) + " |"

    def pct(d):
        return f"{d['p50']:.0f} / {d['p99']:.0f} / {d['max']:.0f}"

    lines = ["| | " + " | ".join(f"{r['rate_hz']} Hz" for r in results) + " |",
             "|---|" + "---|" * len(results),
             row("cycles", lambda r: str(r["cycles"])),
             row("late commands (fraction)", lambda r: f"{r['late_commands']} ({100 * r['late_fraction']:.3f} %)"),
             row("missed cycles", lambda r: str(r["missed_cycles"])),
             row("SYNC → last RPDO p50 / p90 / p99 / p99.9 / max, µs", lambda r: "{p50:.0f} / {p90:.0f} / {p99:.0f} / {p999:.0f} / {max:.0f}".format(**r["latency_us"]))]
    for hop in ("sync_to_state_publish", "state_publish_to_controller_receive",
                "controller_receive_to_publish", "controller_publish_to_gateway_receive"):
        lines.append(row(f"hop {hop.replace('_', ' ')} p50 / p99 / max, µs",
                         lambda r, h=hop: pct(r["hops_us"][h]) if r["hops_us"].get(h) else "-"))
    lines += [
        row("cycle start jitter p50 / p99 / max, µs", lambda r: pct(r["jitter_us"])),
        row("gateway cycle CPU p50 / p99, µs (of which DDS writes)", lambda r: f"{r['gateway_cycle_cpu_us']['p50']:.0f} / {r['gateway_cycle_cpu_us']['p99']:.0f} ({r['gateway_publish_cpu_us']['p50']:.0f} / {r['gateway_publish_cpu_us']['p99']:.0f})"),
        row("deadline missed, debounced / raw (sum of 4 joints)", lambda r: f"{sum(d['debounced'] for d in r['deadline_missed'].values())} / {sum(d['raw'] for d in r['deadline_missed'].values())}"),
        row("held setpoints (sum of 4 joints)", lambda r: str(sum(d["held_setpoints"] for d in r["deadline_missed"].values()))),
        row("step() max, µs (worst joint)", lambda r: f"{max((d['step_time_max_us'] for d in r['deadline_missed'].values()), default=0):.1f}"),
    ]
    names = []
    for r in results:
        names += [n for n in r["cpu_percent"] if n not in names]
    for n in names:
        lines.append(row(f"CPU % {n}", lambda r, n=n: f"{r['cpu_percent'].get(n, 0):.1f}"))
    wake_names = []
    for r in results:
        wake_names += [n for n in r.get("wakeups_per_cycle", {}) if n not in wake_names]
    for n in wake_names:
        lines.append(row(f"wake-ups per cycle {n}", lambda r, n=n: f"{r['wakeups_per_cycle'].get(n, 0):.1f}"))
    if wake_names:
        lines.append(row("wake-ups per cycle total", lambda r: f"{r.get('wakeups_per_cycle_total', 0):.1f}"))
    lines.append(row("load average before / after (1 min)", lambda r: f"{r['load_average']['before'][0]:.2f} / {r['load_average']['after'][0]:.2f}" if "load_average" in r else "-"))
    lines += [row("CPU % total (without recorder)", lambda r: f"{r['cpu_percent_total']:.1f} ({r['cpu_percent_total_without_recorder']:.1f})"),
              row("peak RSS MB gateway / joint1 / arm_sim", lambda r: " / ".join(f"{r['peak_rss_kb'].get(n, 0) / 1024:.0f}" for n in ("gateway", "joint1", "arm_sim")))]
    if all("baseline" in r for r in results):
        for k in ("uds_rtt_us", "dds_rtt_us", "dds_plain_rtt_us", "uds_cross_cpu_rtt_us"):
            lines.append(row(f"baseline {k[:-7]} RTT p50 / p99, µs", lambda r, k=k: f"{r['baseline'][k]['p50']:.0f} / {r['baseline'][k]['p99']:.0f}"))
        lines.append(row("latency p50 / (uds + plain DDS p50) (target ≤ 1.5)", lambda r: f"{r['ratios']['latency_p50_over_uds_plus_dds_p50']:.2f}"))
        lines.append(row("latency p50 / (2 × uds p50)", lambda r: f"{r['ratios']['latency_p50_over_two_uds_p50']:.2f}"))
    return "\n".join(lines) + "\n"


def number_in(low, high, whole=False):
    """argparse type: a finite number (a whole one if `whole`) in [low, high]; NaN, inf and
    anything out of range are usage errors naming the option."""
    def check(text):
        try:
            value = int(text) if whole else float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not a {'whole ' if whole else ''}number")
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"'{text}' is not a finite number")
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"{text} is out of range [{low}, {high}]")
        return value
    return check


def start_log_copy(path):
    """`--log-file`, as in the C++ tools (services/common tool_log): from here on, everything
    written to file descriptor 2, by this script or a child, also goes to `path` (truncated,
    its folder made), through tee(1). False, after saying why, if the file cannot be opened."""
    try:
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        open(path, "w").close()
    except OSError as e:
        print(f"mrac-bench-loop: cannot open log file '{path}': {e.strerror}", file=sys.stderr)
        return False
    sys.stderr.flush()
    tee = subprocess.Popen(["tee", "-a", path], stdin=subprocess.PIPE, stdout=os.dup(2))
    os.dup2(tee.stdin.fileno(), 2)
    tee.stdin.close()

    def finish():
        sys.stderr.flush()
        os.close(2)
        tee.wait(timeout=5)

    atexit.register(finish)
    return True


def main():
    p = argparse.ArgumentParser(prog="mrac-bench-loop", description=__doc__.split("\n\n")[0])
    p.add_argument("--version", action="store_true",
                   help="print the build's version (git describe) and exit (the wrapper answers it)")
    p.add_argument("--bin", required=True, help="folder of mrac-launch (set by the wrapper)")
    p.add_argument("--root", required=True, help="repository root (set by the wrapper)")
    p.add_argument("--rate", type=number_in(10, 2000, whole=True), help="one rate, Hz (default: 100, 500 and 1000)")
    p.add_argument("--duration-s", "--duration", dest="duration", type=number_in(0.1, 86400.0),
                   help="seconds per rate (default 60; --duration is the old spelling)")
    p.add_argument("--json", help="write the results here")
    p.add_argument("--markdown", help="write the table of docs/performance.md here")
    p.add_argument("--out", default="out/bench", help="run folders (default out/bench)")
    p.add_argument("--launch", help="launch file (default deploy/launch/sim.yaml)")
    p.add_argument("--trajectory", default="sine:T=20")
    p.add_argument("--domain", type=number_in(0, 231, whole=True), default=47, help="DDS domain (baselines use +1)")
    p.add_argument("--set", action="append", default=[], help="launch variable NAME=VALUE")
    p.add_argument("--no-rt", action="store_true", help="ignore the launch file's cpu/priority")
    p.add_argument("--dds-profile", help="DDS XML profile for every process and the baseline")
    p.add_argument("--service-args", default="", help='extra service options, e.g. "--mlock"')
    p.add_argument("--priority", type=number_in(1, 99, whole=True), help="SCHED_FIFO priority of every process")
    p.add_argument("--no-baseline", action="store_true")
    p.add_argument("--baseline-s", type=number_in(0.1, 3600.0), default=5.0, help="seconds per baseline")
    p.add_argument("--warmup-s", type=number_in(0.0, 3600.0), default=6.0, help="CPU counted after this")
    p.add_argument("--secure", choices=("NONE", "SIGN", "ENCRYPT"),
                   help="DDS Security on every participant with this rtps protection")
    p.add_argument("--pki", default=os.path.join(tempfile.gettempdir(), "mrac-bench-pki"),
                   help="make-pki folder for --secure (made or kept; default in the temp dir)")
    p.add_argument("--log-file", default="",
                   help="also copy what this tool and its children write to stderr to FILE")
    args = p.parse_args()
    if args.log_file and not start_log_copy(args.log_file):
        return 1
    args.launch = args.launch or os.path.join(args.root, "deploy/launch/sim.yaml")
    if not os.path.isfile(args.launch):
        print(f"mrac-bench-loop: cannot read launch file '{args.launch}'", file=sys.stderr)
        return 2  # bad input (services/common/include/mrac/service/exit_codes.hpp)
    args.out = os.path.abspath(args.out)
    if not any(s.startswith("can_port_sim=") for s in args.set):
        args.set += ["can_port_sim=12898", "can_port_gw=12899"]
    if args.secure:
        args.pki = os.path.abspath(args.pki)
        make_pki(args)
    rates = [args.rate] if args.rate else list(DEFAULT_RATES)
    duration = args.duration if args.duration else 60.0
    results = []
    for rate in rates:
        r = bench(args, rate, duration)
        print_report(r)
        results.append(r)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(markdown(results))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results[0] if len(results) == 1 else {"runs": results}, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
