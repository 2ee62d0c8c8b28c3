# The distributed simulation on one host: recorder, supervisor, arm simulator, gateway, four
# joint controllers and the planner, each a direct child of mrac-launch.
#   build/bin/mrac-launch deploy/launch/sim.yaml [--law pid] [--trajectory sine:T=10]
#       [--duration-s 40] [--lockstep] [--rate 100] [--domain 0] [--out out/run]
# `standby: true` on a joint also starts its hot standby "<name>-backup" (docs/operations.md).
# Each joint controller saves its adapted state to ${out}/state/<participant>.yaml every second
# and at the end; `warm_start: FILE` on a joint starts a later run from it (docs/operations.md).
# Schema and semantics: docs/operations.md. Relative paths in arguments (robot, control)
# resolve against --root, which every service gets.
defaults:
  law: mrac                       # mrac | mrac_dr | pid | tde_ntsm
  trajectory: "sine:T=20"         # hold | sine:T=<s>[,A=<deg>]
  duration_s: 40                  # trajectory seconds; the planner ends the run after them
  rate_hz: 100                    # control rate, 10-2000 Hz; also the arm simulator's period
  lockstep: false                 # true: ${lockstep_flag} is --lockstep (gateway, joints, planner, supervisor, arm_sim)
  bus_log: false                  # true: candump -L logs ${out}/bus_gateway.log, bus_arm_sim.log
  domain: 0
  out: out/run
  log_level: info
  can_port_sim: 11898             # CAN-ETH UDP port of the arm simulator (127.0.0.1)
  can_port_gw: 11899              # CAN-ETH UDP port of the gateway (127.0.0.1)
  robot: deploy/robots/arm4.yaml
  control: deploy/control/paper.yaml
  dds_profile: deploy/dds/loopback.xml  # deploy/dds/interop.xml: samples over UDP, for other DDS implementations
  following_error_deg: 10         # supervisor: |theta - theta_d| limit (the paper-gain laws need room)
  secure: ""                      # DDS Security: a make-pki folder (or --secure DIR); "" = off
  protection: SIGN                # NONE | SIGN | ENCRYPT (or --protection); docs/security.md

# Two cores: the bus side (arm simulator, gateway) on CPU 0 at SCHED_FIFO 60, the controllers on
# CPU 1 at SCHED_FIFO 55, the planner and the supervisor unpinned at SCHED_FIFO 50, the recorder
# unpinned at SCHED_FIFO 40 (the lowest: it must not lose samples, but yields to the loop).
# Measured (docs/performance.md): with two busy loops competing for both cores, 28 late commands in 20 s at 100 Hz without FIFO, 0 with it. Where the OS refuses FIFO
# the child warns and runs on. `--no-rt` ignores `cpu` and `priority`; `--lockstep` ignores
# `priority` (a flat-out FIFO run would starve the recorder).
processes:
  - name: recorder
    exec: mrac-record
    args: [--domain, "${domain}", --root, "${root}", --log-level, "${log_level}",
           --dds-profile, "${dds_profile}",
           --out, "${out}/recording"]
    priority: 40

  - name: supervisor
    exec: mrac-supervisor
    args: [--domain, "${domain}", --root, "${root}", --log-level, "${log_level}",
           --dds-profile, "${dds_profile}",
           --robot, "${robot}", --rate, "${rate_hz}",
           --following-error-deg, "${following_error_deg}", "${standby_flag}", "${lockstep_flag}"]
    priority: 50

  - name: arm_sim
    exec: mrac-arm-sim
    args: [--domain, "${domain}", --root, "${root}", --log-level, "${log_level}",
           --robot, "${robot}", --rate, "${rate_hz}", "${lockstep_flag}",
           "${bus_log_flag}", "${arm_sim_bus_log}",
           --bus, "caneth:${can_port_sim}@127.0.0.1:${can_port_gw}"]
    cpu: [0]
    priority: 60

  - name: gateway
    exec: mrac-gateway
    args: [--domain, "${domain}", --root, "${root}", --log-level, "${log_level}",
           --dds-profile, "${dds_profile}",
           --robot, "${robot}", --rate, "${rate_hz}", "${lockstep_flag}",
           --lockstep-observer, mrac-record,
           --bus, "caneth:${can_port_gw}@127.0.0.1:${can_port_sim}",
           --stats-json, "${out}/gateway_stats.json", "${standby_flag}",
           "${bus_log_flag}", "${gateway_bus_log}"]
    cpu: [0]
    priority: 60

  - name: joint1
    exec: mrac-joint
    args: [--domain, "${domain}", --root, "${root}", --log-level, "${log_level}",
           --dds-profile, "${dds_profile}",
           --joint, 1, --law, "${law}", --rate, "${rate_hz}", "${lockstep_flag}",
           --lockstep-observer, mrac-record, --control, "${control}", --robot, "${robot}", --state-dir, "${out}/state"]
    cpu: [1]
    priority: 55
    restart: on-failure
    max_restarts: 3
    backoff_s: 0.5

  - name: joint2
    exec: mrac-joint
    args: [--domain, "${domain}", --root, "${root}", --log-level, "${log_level}",
           --dds-profile, "${dds_profile}",
           --joint, 2, --law, "${law}", --rate, "${rate_hz}", "${lockstep_flag}",
           --lockstep-observer, mrac-record, --control, "${control}", --robot, "${robot}", --state-dir, "${out}/state"]
    cpu: [1]
    priority: 55
    restart: on-failure
    max_restarts: 3
    backoff_s: 0.5

  - name: joint3
    exec: mrac-joint
    args: [--domain, "${domain}", --root, "${root}", --log-level, "${log_level}",
           --dds-profile, "${dds_profile}",
           --joint, 3, --law, "${law}", --rate, "${rate_hz}", "${lockstep_flag}",
           --lockstep-observer, mrac-record, --control, "${control}", --robot, "${robot}", --state-dir, "${out}/state"]
    cpu: [1]
    priority: 55
    restart: on-failure
    max_restarts: 3
    backoff_s: 0.5

  - name: joint4
    exec: mrac-joint
    args: [--domain, "${domain}", --root, "${root}", --log-level, "${log_level}",
           --dds-profile, "${dds_profile}",
           --joint, 4, --law, "${law}", --rate, "${rate_hz}", "${lockstep_flag}",
           --lockstep-observer, mrac-record, --control, "${control}", --robot, "${robot}", --state-dir, "${out}/state"]
    cpu: [1]
    priority: 55
    restart: on-failure
    max_restarts: 3
    backoff_s: 0.5

  - name: planner
    exec: mrac-planner
    args: [--domain, "${domain}", --root, "${root}", --log-level, "${log_level}",
           --dds-profile, "${dds_profile}",
           --trajectory, "${trajectory}", --duration-s, "${duration_s}", --rate, "${rate_hz}",
           --robot, "${robot}", "${lockstep_flag}", --lockstep-observer, mrac-record]
    priority: 50
    ends_run: true
