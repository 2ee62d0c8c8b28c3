# The bus master's side of CANopen (DriveProxy, SdoClient) and the CiA 301/402 codecs and state
# machine that the simulated drive (libs/drive_sim) uses too. Pure: no sockets, no clocks.
mrac_add_library(drive
  SOURCES
    src/bus_load.cpp
    src/cia301.cpp
    src/cia402.cpp
    src/drive_params.cpp
    src/drive_proxy.cpp
    src/pdo.cpp
    src/sdo.cpp
    src/sdo_client.cpp
  DEPS mrac_common mrac_can_frame mrac_wire)
