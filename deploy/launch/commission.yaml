# Live commissioning of the simulated arm (docs/commissioning.md): the distributed system of
# sim.yaml, with mrac-commission in place of the four mrac-joint controllers (it is the
# participants mrac-joint-1..4) and the planner holding. The run ends when mrac-commission
# exits 0 (its models written); an abort (a bound, the supervisor leaving RUNNING) exits 1.
#   build/bin/mrac-launch deploy/launch/commission.yaml [--out out/commission]
#       [--set excitation_s=20] [--set voltage_limit_v=2] [--set window_deg=10]
#       [--set max_velocity_deg_s=60] [--set joints=1,2,3,4]
#       [--set drive_lag_s=0.002,0.008,0.015,0.001]   (the drives' datasheet lags, divided out)
# Results: ${out}/commissioned.yaml (a control YAML for --control) and ${out}/commissioned.json.
defaults:
  rate_hz: 100
  domain: 0
  out: out/commission
  log_level: info
  can_port_sim: 11898
  can_port_gw: 11899
  robot: deploy/robots/arm4.yaml
  control: deploy/control/paper.yaml
  joints: "1,2,3,4"
  excitation_s: 20
  voltage_limit_v: 2
  window_deg: 10
  max_velocity_deg_s: 60
  drive_lag_s: "0,0,0,0"          # per joint, s; 0: none (docs/commissioning.md)
  following_error_deg: 15         # the planner holds the start pose; the window is +-10 deg

processes:
  - name: supervisor
    exec: mrac-supervisor
    args: [--domain, "${domain}", --root, "${root}", --log-level, "${log_level}",
           --robot, "${robot}", --rate, "${rate_hz}",
           --following-error-deg, "${following_error_deg}"]
    priority: 50

  - name: arm_sim
    exec: mrac-arm-sim
    args: [--domain, "${domain}", --root, "${root}", --log-level, "${log_level}",
           --robot, "${robot}", --rate, "${rate_hz}",
           --bus, "caneth:${can_port_sim}@127.0.0.1:${can_port_gw}"]
    cpu: [0]
    priority: 60

  - name: gateway
    exec: mrac-gateway
    args: [--domain, "${domain}", --root, "${root}", --log-level, "${log_level}",
           --robot, "${robot}", --rate, "${rate_hz}",
           --bus, "caneth:${can_port_gw}@127.0.0.1:${can_port_sim}",
           --stats-json, "${out}/gateway_stats.json"]
    cpu: [0]
    priority: 60

  - name: commission
    exec: mrac-commission
    security_role: commissioning  # its participants are mrac-joint-N; the role is its own
    args: [--domain, "${domain}", --root, "${root}", --log-level, "${log_level}",
           --joints, "${joints}", --rate, "${rate_hz}", --control, "${control}",
           --excitation-s, "${excitation_s}", --voltage-limit-v, "${voltage_limit_v}",
           --window-deg, "${window_deg}", --max-velocity-deg-s, "${max_velocity_deg_s}",
           --drive-lag-s, "${drive_lag_s}",
           --out, "${out}/commissioned.yaml", --json, "${out}/commissioned.json"]
    cpu: [1]
    priority: 55
    ends_run: true

  - name: planner
    exec: mrac-planner
    args: [--domain, "${domain}", --root, "${root}", --log-level, "${log_level}",
           --trajectory, hold, --duration-s, 0, --rate, "${rate_hz}", --robot, "${robot}"]
    priority: 50
