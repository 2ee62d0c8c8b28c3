# The simulated CiA 402 drive, the other side of the bus from libs/drive's master: NMT slave,
# SDO server and object dictionary, PDOs, EMCY, the drive's own fault checks. Built on the
# CANopen codecs and the CiA 402 state machine of libs/drive. Pure: no sockets, no clocks.
mrac_add_library(drive_sim
  SOURCES src/simulated_drive.cpp src/simulated_drive_sdo.cpp
  DEPS mrac_drive mrac_common mrac_can_frame mrac_wire)
