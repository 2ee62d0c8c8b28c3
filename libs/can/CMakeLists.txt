# The frame type alone, header-only: libs/drive codecs use it without any bus I/O.
add_library(mrac_can_frame INTERFACE)
target_include_directories(mrac_can_frame INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The bus: the CanBus seam, SocketCAN and CAN-ETH (UDP) backends, the CAN-ETH codec, bus logs
# and a fault-injecting decorator for tests. Services link it; pure libraries never do.
mrac_add_library(can
  SOURCES
    src/bus_log.cpp
    src/bus_uri.cpp
    src/can_bus.cpp
    src/caneth_bus.cpp
    src/caneth_codec.cpp
    src/faulty_bus.cpp
    src/socketcan_bus.cpp
  DEPS mrac_can_frame mrac_common)
