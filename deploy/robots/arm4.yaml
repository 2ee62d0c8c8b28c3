# The reference 4-DOF lab arm (docs/arm.md): the plant that mrac-arm-sim simulates.
# Every key carries its unit as a suffix. Loaded and validated by libs/config.
#
# Sections:
#   arm:     kinematics, links, motors, gears, friction, encoders, limits, brakes (libs/sim)
#   drives:  the simulated CiA 402 drives and the CANopen timing (libs/drive)
#   bus:     the CAN bus: PDO mapping, optional physical bitrate (libs/can, libs/drive)
