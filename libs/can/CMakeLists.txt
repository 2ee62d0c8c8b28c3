# The frame type alone, header-only: libs/drive codecs use it without any bus I/O.
add_library(mrac_can_frame INTERFACE)
target_include_directories(mrac_can_frame INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# (the CAN engineer adds the mrac_can library below)
