# Topic types. fastddsgen runs at build time; generated code never enters the source tree.
file(GLOB MRAC_IDLS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.idl)
mrac_generate_idl(mrac_msgs IDLS ${MRAC_IDLS})
