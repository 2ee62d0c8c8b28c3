# A new goal for the planner, written to /mrac/motion_request; mrac-ros2-bridge forwards it to
# MotionRequest (idl/MotionRequest.idl), field for field.
uint64 request_id
int64 stamp_ns
uint8 kind                      # 0 hold, 1 sine, 2 point-to-point
uint8[3] reserved
float64[4] goal_position_rad    # point-to-point goal per joint
float64[4] sine_amplitude_rad
float64[4] sine_phase_rad
float64 sine_period_s
float64 duration_s              # sine: how long to run (0 = until the next request)
float64 velocity_scale          # 0-1 of the configured limits (point-to-point)
