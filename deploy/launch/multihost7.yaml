# The distributed simulation with every joint controller on a host of its own: seven hosts
# (docs/deployment.md). Run `mrac-launch deploy/launch/multihost7.yaml --host NAME` on each; without
# --host it prints the plan. As multihost.yaml otherwise (docs/deployment.md).
hosts:
  - name: io
    address: 10.77.14.1
    processes: [arm_sim, gateway]
  - name: safety
    address: 10.77.14.2
    processes: [supervisor]
  - name: joint1
    address: 10.77.14.3
    processes: [joint1]
  - name: joint2
    address: 10.77.14.4
    processes: [joint2]
  - name: joint3
    address: 10.77.14.5
    processes: [joint3]
  - name: joint4
    address: 10.77.14.6
    processes: [joint4]
  - name: motion
    address: 10.77.14.7
    processes: [planner, recorder]

discovery:
  mode: static

defaults:
  law: mrac                       # mrac | mrac_dr | pid | tde_ntsm
  trajectory: "sine:T=20"         # hold | sine:T=<s>[,A=<deg>]
  duration_s: 40                  # trajectory seconds; the planner ends the run after them
  rate_hz: 100                    # control rate, 10-2000 Hz; also the arm simulator's period
  lockstep: false                 # true: ${lockstep_flag} is --lockstep (gateway, joints, planner, supervisor, arm_sim)
  domain: 0
  out: out/run
  log_level: info
  can_port_sim: 11898             # CAN-ETH UDP port of the arm simulator (127.0.0.1)
  can_port_gw: 11899              # CAN-ETH UDP port of the gateway (127.0.0.1)
  robot: deploy/robots/arm4.yaml
  control: deploy/control/paper.yaml
  following_error_deg: 10         # supervisor: |theta - theta_d| limit (the paper-gain laws need room)

# Two cores: the bus side (arm simulator, gateway) on CPU 0 at SCHED_FIFO 60, the controllers on
# CPU 1 at SCHED_FIFO 55, the planner and the supervisor unpinned at SCHED_FIFO 50, the recorder
# unpinned at SCHED_FIFO 40 (the lowest: it must not lose samples, but yields to the loop). Measured (docs/performance.md): with two busy loops competing for both
# cores, 28 late commands in 20 s at 100 Hz without FIFO, 0 with it. Where the OS refuses FIFO
# the child warns and runs on. `--no-rt` ignores `cpu` and `priority`; `--lockstep` ignores
# `priority` (a flat-out FIFO run would starve the recorder).
processes:
  - name: recorder
    exec: mrac-record
    args: [--domain, "${domain}", --dds-profile, "${dds_profile}", --root, "${root}", --log-level, "${log_level}",
           --out, "${out}/recording"]
    priority: 40

  - name: supervisor
    exec: mrac-supervisor
    args: [--domain, "${domain}", --dds-profile, "${dds_profile}", --root, "${root}", --log-level, "${log_level}",
           --robot, "${robot}", --rate, "${rate_hz}",
           --following-error-deg, "${following_error_deg}", "${lockstep_flag}"]
    priority: 50

  - name: arm_sim
    exec: mrac-arm-sim            # no DDS: CAN-ETH only, so no --dds-profile
    args: [--domain, "${domain}", --root, "${root}", --log-level, "${log_level}",
           --robot, "${robot}", --rate, "${rate_hz}", "${lockstep_flag}",
           --bus, "caneth:${can_port_sim}@127.0.0.1:${can_port_gw}"]
    cpu: [0]
    priority: 60

  - name: gateway
    exec: mrac-gateway
    args: [--domain, "${domain}", --dds-profile, "${dds_profile}", --root, "${root}", --log-level, "${log_level}",
           --robot, "${robot}", --rate, "${rate_hz}", "${lockstep_flag}",
           --lockstep-observer, mrac-record,
           --bus, "caneth:${can_port_gw}@127.0.0.1:${can_port_sim}",
           --stats-json, "${out}/gateway_stats.json"]
    cpu: [0]
    priority: 60

  - name: joint1
    exec: mrac-joint
    args: [--domain, "${domain}", --dds-profile, "${dds_profile}", --root, "${root}", --log-level, "${log_level}",
           --joint, 1, --law, "${law}", --rate, "${rate_hz}", "${lockstep_flag}",
           --lockstep-observer, mrac-record, --control, "${control}", --robot, "${robot}"]
    cpu: [1]
    priority: 55
    restart: on-failure
    max_restarts: 3
    backoff_s: 0.5

  - name: joint2
    exec: mrac-joint
    args: [--domain, "${domain}", --dds-profile, "${dds_profile}", --root, "${root}", --log-level, "${log_level}",
           --joint, 2, --law, "${law}", --rate, "${rate_hz}", "${lockstep_flag}",
           --lockstep-observer, mrac-record, --control, "${control}", --robot, "${robot}"]
    cpu: [1]
    priority: 55
    restart: on-failure
    max_restarts: 3
    backoff_s: 0.5

  - name: joint3
    exec: mrac-joint
    args: [--domain, "${domain}", --dds-profile, "${dds_profile}", --root, "${root}", --log-level, "${log_level}",
           --joint, 3, --law, "${law}", --rate, "${rate_hz}", "${lockstep_flag}",
           --lockstep-observer, mrac-record, --control, "${control}", --robot, "${robot}"]
    cpu: [1]
    priority: 55
    restart: on-failure
    max_restarts: 3
    backoff_s: 0.5

  - name: joint4
    exec: mrac-joint
    args: [--domain, "${domain}", --dds-profile, "${dds_profile}", --root, "${root}", --log-level, "${log_level}",
           --joint, 4, --law, "${law}", --rate, "${rate_hz}", "${lockstep_flag}",
           --lockstep-observer, mrac-record, --control, "${control}", --robot, "${robot}"]
    cpu: [1]
    priority: 55
    restart: on-failure
    max_restarts: 3
    backoff_s: 0.5

  - name: planner
    exec: mrac-planner
    args: [--domain, "${domain}", --dds-profile, "${dds_profile}", --root, "${root}", --log-level, "${log_level}",
           --trajectory, "${trajectory}", --duration-s, "${duration_s}", --rate, "${rate_hz}",
           --robot, "${robot}", "${lockstep_flag}", --lockstep-observer, mrac-record]
    priority: 50
    ends_run: true
