# Control-law parameters for the 4-DOF arm: the paper's Table 1 plus our mrac_dr.
# Angles in degrees, commands in volts (the paper's units). Loaded and validated by
# mrac::config::load_control_config_file(); unknown keys are errors.
#
# Nominal joint models θ̈ = −a·θ̇ + K·u at q = 0 (arm straight up), from issue 3's motor table:
#   K = η·N·kt·4.8/(R·J)·(180/π),  a = (η·N²·kt²/R + viscous)/J,  J = M_ii(0) (rotor included),
# the values of mrac::sim::nominal_joint_model() for deploy/robots/arm4.yaml (docs/arm.md).
# The mrac_dr values, tuned on a scratch model, were confirmed on libs/sim by mrac-experiment
# (docs/experiment.md).

voltage_limit_v: 5.0          # ±5 V drive command, as in the paper

reference_model:              # eq. (6), the paper's values for every joint
  natural_frequency_rad_s: 16.5
  damping_ratio: 0.9103

joints:
  # ---------------------------------------------------------------- joint 1 (yaw, RE 40)
  - nominal_gain_deg_s2_per_v: 6770.3
    nominal_damping_per_s: 79.95
    pid:                      # Table 1 (Ziegler–Nichols, second method)
      kp_v_per_deg: 0.552
      ki_v_per_deg_s: 0.0
      kd_v_s_per_deg: 0.006
      derivative_filter_time_constant_s: 0.005
    tde_ntsm:                 # Table 1
      inertia_v_s2_per_deg: 4.2e-4
      exponent_a: 19
      exponent_b: 15
      surface_gain_c: 0.1
      switching_gain_deg_s2: 180
      boundary_layer_deg: 5
    mrac:                     # Table 1; the paper's law, started from the nominal gains
      gamma1: 5.0e-3
      gamma2: 1.0e-3
      p12: 2.0e-2
      p22: 5.0e-3
      initial_gains: nominal
      reference_hold: zero_order
      sigma_leakage: 0.0
      freeze_on_saturation: false
    mrac_dr:                  # docs/mrac_dr.md
      gamma1: 1.5e-2
      gamma2: 3.0e-3
      p12: 2.0e-2
      p22: 5.0e-3
      initial_gains: nominal
      reference_hold: first_order
      sigma_leakage: 30.0     # the 0.03° encoder's velocity noise would bias k̂2
      freeze_on_saturation: true
      projection:             # [¼, 4]× the nominal k1 and φ; k2 within ±120/s of damping
        k1_v_per_deg: [-0.165, -0.0103]
        k2_v_s_per_deg: [-0.0111, 0.0253]
        phi_v_per_deg: [0.0103, 0.165]
      disturbance_bandwidth_rad_s: 100.0
      disturbance_limit_v: 3.0
      adaptation_filter_time_constant_s: 0.02

  # ---------------------------------------------------------------- joint 2 (pitch, RE 35)
  - nominal_gain_deg_s2_per_v: 5015.4
    nominal_damping_per_s: 30.61
    pid:
      kp_v_per_deg: 0.17
      ki_v_per_deg_s: 0.0
      kd_v_s_per_deg: 0.004
      derivative_filter_time_constant_s: 0.005
    tde_ntsm:
      inertia_v_s2_per_deg: 9.1e-5
      exponent_a: 21
      exponent_b: 19
      surface_gain_c: 0.08
      switching_gain_deg_s2: 180
      boundary_layer_deg: 4
    mrac:
      gamma1: 1.0e-3
      gamma2: 5.0e-4
      p12: 6.0e-3
      p22: 8.0e-4
      initial_gains: nominal
      reference_hold: zero_order
      sigma_leakage: 0.0
      freeze_on_saturation: false
    mrac_dr:
      gamma1: 3.0e-3
      gamma2: 1.5e-3
      p12: 6.0e-3
      p22: 8.0e-4
      initial_gains: nominal
      reference_hold: first_order
      sigma_leakage: 0.0
      freeze_on_saturation: true
      projection:
        k1_v_per_deg: [-0.217, -0.0136]
        k2_v_s_per_deg: [-0.0238, 0.0240]
        phi_v_per_deg: [0.0136, 0.217]
      disturbance_bandwidth_rad_s: 150.0
      disturbance_limit_v: 3.0
      adaptation_filter_time_constant_s: 0.02

  # ---------------------------------------------------------------- joint 3 (pitch, RE 30)
  - nominal_gain_deg_s2_per_v: 9775.7
    nominal_damping_per_s: 98.93
    pid:
      kp_v_per_deg: 0.15
      ki_v_per_deg_s: 0.0
      kd_v_s_per_deg: 0.0039
      derivative_filter_time_constant_s: 0.005
    tde_ntsm:
      inertia_v_s2_per_deg: 9.7e-5
      exponent_a: 21
      exponent_b: 19
      surface_gain_c: 0.08
      switching_gain_deg_s2: 180
      boundary_layer_deg: 2
    mrac:
      gamma1: 5.0e-3
      gamma2: 1.0e-3
      p12: 5.0e-3
      p22: 8.0e-4
      initial_gains: nominal
      reference_hold: zero_order
      sigma_leakage: 0.0
      freeze_on_saturation: false
    mrac_dr:
      gamma1: 1.5e-2
      gamma2: 3.0e-3
      p12: 5.0e-3
      p22: 8.0e-4
      initial_gains: nominal
      reference_hold: first_order
      sigma_leakage: 0.0
      freeze_on_saturation: true
      projection:
        k1_v_per_deg: [-0.111, -0.00696]
        k2_v_s_per_deg: [-0.00523, 0.0193]
        phi_v_per_deg: [0.00696, 0.111]
      disturbance_bandwidth_rad_s: 150.0
      disturbance_limit_v: 3.0
      adaptation_filter_time_constant_s: 0.02

  # ---------------------------------------------------------------- joint 4 (pitch, RE 25)
  - nominal_gain_deg_s2_per_v: 20517.9
    nominal_damping_per_s: 112.51
    pid:
      kp_v_per_deg: 0.122
      ki_v_per_deg_s: 0.0
      kd_v_s_per_deg: 0.0015
      derivative_filter_time_constant_s: 0.005
    tde_ntsm:
      inertia_v_s2_per_deg: 2.23e-5
      exponent_a: 9
      exponent_b: 7
      surface_gain_c: 0.95
      switching_gain_deg_s2: 180
      boundary_layer_deg: 3
    mrac:
      gamma1: 2.0e-3
      gamma2: 5.0e-4
      p12: 2.0e-3
      p22: 1.0e-3
      initial_gains: nominal
      reference_hold: zero_order
      sigma_leakage: 0.0
      freeze_on_saturation: false
    mrac_dr:
      gamma1: 6.0e-3
      gamma2: 1.5e-3
      p12: 2.0e-3
      p22: 1.0e-3
      initial_gains: nominal
      reference_hold: first_order
      sigma_leakage: 0.0
      freeze_on_saturation: true
      projection:
        k1_v_per_deg: [-0.0531, -0.00331]
        k2_v_s_per_deg: [-0.00183, 0.00987]
        phi_v_per_deg: [0.00331, 0.0531]
      disturbance_bandwidth_rad_s: 150.0
      disturbance_limit_v: 3.0
      adaptation_filter_time_constant_s: 0.02
