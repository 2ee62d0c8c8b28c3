# The idealised arm (docs/arm.md): rigid joints, no sensor noise, no drive lag or dead
# time, no backlash, no stiction. Kept for comparison; deploy/robots/arm4.yaml is the arm
# calibrated to the paper's lab arm that every tool uses by default.
# Every key carries its unit as a suffix. Loaded and validated by libs/config.
#
# Sections:
#   arm:     kinematics, links, motors, gears, friction, encoders, limits, brakes (libs/sim)
#   drives:  the simulated CiA 402 drives and the CANopen timing (libs/drive)
#   bus:     the CAN bus: PDO mapping, optional physical bitrate (libs/can, libs/drive)

arm:
  # Joint 1 is yaw about the vertical; joints 2-4 are parallel horizontal pitch axes;
  # q2 = q3 = q4 = 0 points the arm straight up. Joint ids 1-4 are indices 0-3 in code.
  shoulder_height_m: 0.10
  turret_inertia_kg_m2: 0.040       # everything joint 1 turns below the shoulder, about z
  gear_efficiency: 0.70             # on the motor torque
  driver_gain_v_per_v: 4.8          # voltage-mode driver: +-5 V command -> +-24 V motor
  command_limit_v: 5.0
  max_step_s: 0.0005                # largest internal RK4 step
  payload_kg: 0.0                   # point mass at the tool point at start-up
  gravity_m_s2: 9.80665
  # Pitch links; inertias are principal, about the centre of mass: x in the arm plane,
  # y the pitch axis, z the long axis. com_m is measured from the proximal joint.
  links:
    - {id: 2, mass_kg: 0.65, length_m: 0.20, com_m: 0.063,
       inertia_x_kg_m2: 2.4e-3, inertia_y_kg_m2: 2.2e-3, inertia_z_kg_m2: 4.0e-4}
    - {id: 3, mass_kg: 0.43, length_m: 0.18, com_m: 0.055,
       inertia_x_kg_m2: 1.6e-3, inertia_y_kg_m2: 1.5e-3, inertia_z_kg_m2: 2.0e-4}
    - {id: 4, mass_kg: 0.20, length_m: 0.12, com_m: 0.040,   # length: joint 4 to the tool point
       inertia_x_kg_m2: 3.5e-4, inertia_y_kg_m2: 3.0e-4, inertia_z_kg_m2: 1.0e-4}
  # Motors: approximate maxon RE catalogue values; kt is also the back-EMF constant.
  # Brakes hold 2.5-3x the worst-case gravity torque with a 0.5 kg payload.
  joints:
    - id: 1                         # maxon RE 40
      resistance_ohm: 1.16
      torque_constant_nm_per_a: 0.0603
      rotor_inertia_kg_m2: 1.34e-5
      gear_ratio: 53
      current_limit_a: 6.4
      coulomb_friction_nm: 0.20
      viscous_friction_nm_s_per_rad: 0.10
      friction_smoothing_deg_s: 0.3
      encoder_resolution_deg: 0.03
      brake_torque_nm: 5.0
      min_position_deg: -170
      max_position_deg: 170
      velocity_limit_deg_s: 180
      initial_position_deg: 0
    - id: 2                         # maxon RE 35
      resistance_ohm: 0.70
      torque_constant_nm_per_a: 0.0305
      rotor_inertia_kg_m2: 6.7e-6
      gear_ratio: 53
      current_limit_a: 7.0
      coulomb_friction_nm: 0.12
      viscous_friction_nm_s_per_rad: 0.10
      friction_smoothing_deg_s: 0.3
      encoder_resolution_deg: 0.0035
      brake_torque_nm: 12.0
      min_position_deg: -120
      max_position_deg: 120
      velocity_limit_deg_s: 180
      initial_position_deg: 0
    - id: 3                         # maxon RE 30
      resistance_ohm: 2.52
      torque_constant_nm_per_a: 0.0538
      rotor_inertia_kg_m2: 3.33e-6
      gear_ratio: 51
      current_limit_a: 3.3
      coulomb_friction_nm: 0.08
      viscous_friction_nm_s_per_rad: 0.03
      friction_smoothing_deg_s: 0.3
      encoder_resolution_deg: 0.0035
      brake_torque_nm: 6.0
      min_position_deg: -120
      max_position_deg: 120
      velocity_limit_deg_s: 180
      initial_position_deg: 0
    - id: 4                         # maxon RE 25
      resistance_ohm: 8.00
      torque_constant_nm_per_a: 0.0450
      rotor_inertia_kg_m2: 1.03e-6
      gear_ratio: 33
      current_limit_a: 1.25
      coulomb_friction_nm: 0.015
      viscous_friction_nm_s_per_rad: 0.003
      friction_smoothing_deg_s: 0.3
      encoder_resolution_deg: 0.0055
      brake_torque_nm: 2.0
      min_position_deg: -120
      max_position_deg: 120
      velocity_limit_deg_s: 180
      initial_position_deg: 0

# The simulated CiA 402 drives and the CANopen timing (docs/can-protocol.md).
drives:
  heartbeat_producer_ms: 100         # 0x1017 of each drive
  master_heartbeat_producer_ms: 50   # the gateway's own heartbeat, node 0x7F
  master_heartbeat_consumer_ms: 150  # written by the gateway to each drive's 0x1016 sub 1
  drive_heartbeat_timeout_ms: 300    # gateway: a drive heartbeat older than this is a fault
  abort_connection_option: 3         # 0x6007: 0 none, 1 fault, 2 disable voltage, 3 quick stop
  quick_stop_option: 2               # 0x605A: 0, 1, 2 (then Switch on disabled), 5, 6 (stay)
  quick_stop_ramp_v_per_s: 50        # 5 V to 0 V in 100 ms
  slow_down_ramp_v_per_s: 10         # 5 V to 0 V in 500 ms
  over_current_time_ms: 500          # at the current limit this long: EMCY 0x2310 and Fault
  sync_timeout_ms: 100               # arm_sim: no SYNC this long, free-run in real time
  sdo_timeout_ms: 100                # gateway: SDO client timeout

# The CAN bus. Set bitrate_bps for a physical bus: the gateway then checks the bus load.
bus:
  uri: caneth:11898@127.0.0.1:11899  # or socketcan:can0
  mapping: default                   # default | packed (docs/can-protocol.md)
  # bitrate_bps: 1000000
