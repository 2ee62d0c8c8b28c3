add_library(mrac_test_support STATIC process.cpp capture.cpp)
target_include_directories(mrac_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mrac_test_support PRIVATE MRAC_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  MRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(mrac_test_support PRIVATE mrac_warnings)
