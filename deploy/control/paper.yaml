# Control-law parameters for the 4-DOF arm: the paper's Table 1 plus our mrac_dr.
# Angles in degrees, commands in volts (the paper's units). Loaded and validated by
# mrac::config::load_control_config_file(); unknown keys are errors.
#
# Two nominal joint models θ̈ = −a·θ̇ + g_s·θ + K·u at q = 0 (arm straight up):
# - per joint (nominal_*): the paper's MRAC, whose authors determined the plant "through
#   simulation and trial and error". These are the identified, linearised plant of
#   deploy/robots/arm4.yaml (mrac::sim::nominal_joint_model(): rigid joints, rotor included,
#   gear drag, the gravity stiffness g_s of eq. (4) at the pose; docs/arm.md);
# - under mrac_dr: a DATASHEET-LEVEL ESTIMATE, what a user has before commissioning: the
#   catalogue motor (kt, R at 25 °C, rotor inertia), the gear ratio, the gearhead's catalogue
#   maximum efficiency 0.75 (the real gear is not on the datasheet), link inertias and masses
#   from CAD, no gear drag (unknown), no compliance, lag or dead time. mrac_dr never reads the
#   simulator's model; mrac-experiment prints this estimate's error against the linearised
#   plant (K0 +7%, a0 -2% to +6%).
#   K0 = 0.75·N·kt·4.8/(R·J)·(180/π),  a0 = 0.75·N²·kt²/(R·J),  g_s0 = g·Σe/J (CAD).

voltage_limit_v: 5.0          # ±5 V drive command, as in the paper

reference_model:              # eq. (6), the paper's values for every joint
  natural_frequency_rad_s: 16.5
  damping_ratio: 0.9103

joints:
  # ---------------------------------------------------------------- joint 1 (yaw, RE 40)
  - nominal_gain_deg_s2_per_v: 2386.4
    nominal_damping_per_s: 84.4
    nominal_gravity_stiffness_per_s2: 0.0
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
      nominal_gain_deg_s2_per_v: 2556.9     # datasheet estimate (above)
      nominal_damping_per_s: 84.31
      nominal_gravity_stiffness_per_s2: 0.0
      gamma1: 1.5e-2
      gamma2: 3.0e-3
      p12: 2.0e-2
      p22: 5.0e-3
      initial_gains: nominal
      reference_hold: first_order
      reference_model:        # its own: better damped (docs/mrac_dr.md, "Retuned")
        natural_frequency_rad_s: 16.5
        damping_ratio: 1.2
      sigma_leakage: 30.0     # the 0.03° encoder's velocity noise would bias k̂2
      freeze_on_saturation: true
      projection:             # [¼, 4]× the ideal k1 and φ of its reference model; k2 ±120/s
        k1_v_per_deg: [-0.426, -0.0266]
        k2_v_s_per_deg: [-0.0294, 0.0644]
        phi_v_per_deg: [0.0266, 0.426]
      disturbance_bandwidth_rad_s: 100.0
      disturbance_limit_v: 3.0
      adaptation_filter_time_constant_s: 0.02
      # Robust adaptation (docs/mrac_dr.md), 0 = off; measured on and off in
      # docs/experiment.md (mrac-experiment --scenario adapt_start|adapt_noise|adapt_payload).
      e_modification: 0.0             # nu [1/deg]: leakage nu*|s| towards the nominal gains
      gradient_normalisation: 0.0     # kappa [1/deg^2]: eq. (12) divided by 1 + kappa*|w|^2
      dead_zone_sigmas: 0.0           # dead zone on s, in sigmas of the measured noise's s
      # Projection from the commissioned model's standard errors (nominal_gain_stderr_deg_s2_per_v
      # and nominal_damping_stderr_per_s, written by mrac-commission) instead of the box above;
      # without them the box above is used.
      projection_confidence_sigmas: 4.0
      observer_command_delay_s: 0.01   # the command's dead time in the observer (docs/mrac_dr.md)
      # Observer bandwidth back-off (docs/mrac_dr.md): off on joint 1, whose payload response
      # is stable and whose 0.01 deg noise alone would lower the observer's bandwidth.
      observer_backoff_limit_v: 0.0

  # ---------------------------------------------------------------- joint 2 (pitch, RE 35)
  - nominal_gain_deg_s2_per_v: 7791.6
    nominal_damping_per_s: 32.16
    nominal_gravity_stiffness_per_s2: 26.0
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
      nominal_gain_deg_s2_per_v: 8348.1     # datasheet estimate (above)
      nominal_damping_per_s: 31.58
      nominal_gravity_stiffness_per_s2: 26.0
      gamma1: 3.0e-3
      gamma2: 1.5e-3
      p12: 6.0e-3
      p22: 8.0e-4
      initial_gains: nominal
      reference_hold: first_order
      sigma_leakage: 0.0
      freeze_on_saturation: true
      projection:
        k1_v_per_deg: [-0.143, -0.00893]
        k2_v_s_per_deg: [-0.0142, 0.0146]
        phi_v_per_deg: [0.00815, 0.13]
      disturbance_bandwidth_rad_s: 150.0
      disturbance_limit_v: 3.0
      adaptation_filter_time_constant_s: 0.02
      e_modification: 0.0
      gradient_normalisation: 0.0
      dead_zone_sigmas: 0.0
      projection_confidence_sigmas: 4.0
      # Observer bandwidth back-off (docs/mrac_dr.md): a payload lowers this compliant joint's
      # resonance into the observer's band; while the compensation oscillates (RMS in 3-60
      # rad/s above this level) the observer's bandwidth drops towards the floor.
      observer_backoff_limit_v: 0.05
      observer_min_bandwidth_rad_s: 10.0

  # ---------------------------------------------------------------- joint 3 (pitch, RE 30)
  - nominal_gain_deg_s2_per_v: 13694.0
    nominal_damping_per_s: 98.08
    nominal_gravity_stiffness_per_s2: 30.9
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
      nominal_gain_deg_s2_per_v: 14672.1     # datasheet estimate (above)
      nominal_damping_per_s: 104.40
      nominal_gravity_stiffness_per_s2: 30.9
      gamma1: 1.5e-2
      gamma2: 3.0e-3
      p12: 5.0e-3
      p22: 8.0e-4
      initial_gains: nominal
      reference_hold: first_order
      sigma_leakage: 0.0
      freeze_on_saturation: true
      projection:
        k1_v_per_deg: [-0.0826, -0.00517]
        k2_v_s_per_deg: [-0.00311, 0.0132]
        phi_v_per_deg: [0.00464, 0.0742]
      disturbance_bandwidth_rad_s: 40.0   # with loop_from_ultimate_gain (below)
      disturbance_limit_v: 3.0
      adaptation_filter_time_constant_s: 0.02
      e_modification: 0.0
      gradient_normalisation: 0.0
      dead_zone_sigmas: 0.0
      projection_confidence_sigmas: 4.0
      # Observer bandwidth back-off (docs/mrac_dr.md): a payload lowers this compliant joint's
      # resonance into the observer's band; while the compensation oscillates (RMS in 3-60
      # rad/s above this level) the observer's bandwidth drops towards the floor.
      observer_backoff_limit_v: 0.05
      observer_min_bandwidth_rad_s: 10.0
      # Loop from the joint's measured ultimate gain (docs/mrac_dr.md, "The loop from the
      # measured ultimate gain"): wn = 0.54*2*pi/Tu = 16.5 rad/s (the cap binds), xi raised to
      # a0/(2*wn) = 3.2, so k2 = 0 (no positive velocity feedback); it needs the observer's
      # bandwidth at 40 rad/s (at 150 the loop rings at 1/Tu). k2 does not adapt (box width 0).
      loop_from_ultimate_gain:
        gain_fraction: 0.5             # rho: |k1| <= 0.5 Ku
        max_bandwidth_fraction: 0.54   # beta: wn <= 0.54 * 2*pi/Tu
        max_gain_fraction: 0.5         # the adapted |k1| <= 0.5 Ku
        velocity_gain_fraction: 0.0    # k2 stays at k2* = 0
        measured_ultimate_gain_v_per_deg: 0.2463   # MEASURED: mrac-zn-tune on arm4.yaml, 100 Hz
        measured_ultimate_period_s: 0.206          # MEASURED: mrac-zn-tune on arm4.yaml, 100 Hz
      # Loop guard (docs/mrac_dr.md, "The loop guard"): OFF in this file. It hands a joint to its
      # pid: section once the error against the reference model has exceeded a band by a CUSUM
      # budget; it also trips on a poor start (initial gains x0.3) and on the +0.5 kg payload
      # step, where mrac_dr itself holds. The Monte-Carlo measured it with 3 deg / 0.1 deg*s on
      # this joint and 1 deg / 0.05 deg*s on the others:
      # loop_guard_error_deg: 3.0
      # loop_guard_budget_deg_s: 0.1

  # ---------------------------------------------------------------- joint 4 (pitch, RE 25)
  - nominal_gain_deg_s2_per_v: 31875.4
    nominal_damping_per_s: 121.22
    nominal_gravity_stiffness_per_s2: 45.0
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
      nominal_gain_deg_s2_per_v: 34152.2     # datasheet estimate (above)
      nominal_damping_per_s: 118.68
      nominal_gravity_stiffness_per_s2: 45.0
      gamma1: 6.0e-3
      gamma2: 1.5e-3
      p12: 2.0e-3
      p22: 1.0e-3
      initial_gains: nominal
      reference_hold: first_order
      sigma_leakage: 0.0
      freeze_on_saturation: true
      projection:
        k1_v_per_deg: [-0.0372, -0.00232]
        k2_v_s_per_deg: [-0.000918, 0.00611]
        phi_v_per_deg: [0.00199, 0.0319]
      disturbance_bandwidth_rad_s: 150.0
      disturbance_limit_v: 3.0
      adaptation_filter_time_constant_s: 0.02
      e_modification: 0.0
      gradient_normalisation: 0.0
      dead_zone_sigmas: 0.0
      projection_confidence_sigmas: 4.0
      # Observer bandwidth back-off (docs/mrac_dr.md): a payload lowers this compliant joint's
      # resonance into the observer's band; while the compensation oscillates (RMS in 3-60
      # rad/s above this level) the observer's bandwidth drops towards the floor.
      observer_backoff_limit_v: 0.05
      observer_min_bandwidth_rad_s: 10.0
      observer_command_delay_s: 0.01   # one period, commissioning's 9.8 ms (docs/mrac_dr.md)
      # Loop stiffness from the joint's measured ultimate gain (docs/mrac_dr.md, "The loop from
      # the measured ultimate gain"): wn = min(sqrt(rho*Ku*K0), beta*2*pi/Tu), xi at least
      # a0/(2*wn) (no positive velocity feedback), a projection box in fractions of Ku.
      # mrac-experiment replaces the measurement with its own on the plant it runs.
      loop_from_ultimate_gain:
        gain_fraction: 0.5             # rho: |k1| <= 0.5 Ku
        max_bandwidth_fraction: 0.8    # beta: wn <= 0.8 * 2*pi/Tu (binds: 48.3 rad/s)
        max_gain_fraction: 0.5         # the adapted |k1| <= 0.5 Ku
        velocity_gain_fraction: 0.05   # the adapted k2 within k2* +- 0.05 Ku Tu/(2 pi)
        measured_ultimate_gain_v_per_deg: 0.2124   # MEASURED: mrac-zn-tune on arm4.yaml, 100 Hz
        measured_ultimate_period_s: 0.104          # MEASURED: mrac-zn-tune on arm4.yaml, 100 Hz
