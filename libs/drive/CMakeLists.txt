# CiA 301/402 codecs, state machines and the simulated drive logic. Pure: no sockets, no clocks.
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
    src/simulated_drive.cpp
    src/simulated_drive_sdo.cpp
  DEPS mrac_common mrac_can_frame mrac_wire)
