# One joint's state, republished by mrac-ros2-bridge on /mrac/joint_states (one message per
# joint per period). The fields of mrac::msg::JointState (idl/JointState.idl), unkeyed.
uint32 joint_id          # 1-4, the drive's CANopen node id
uint64 seq               # gateway cycle number
int64 stamp_ns           # when the gateway published it, CLOCK_REALTIME ns
int64 sync_stamp_ns      # when the gateway sent the SYNC of this cycle
float64 position_rad
float64 velocity_rad_s
float64 applied_voltage_v
float64 current_a
int32 position_counts
int32 velocity_counts_s
uint16 statusword
uint8 drive_state
uint8 flags
