add_library(mrac_test_support STATIC process.cpp capture.cpp)
target_include_directories(mrac_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mrac_test_support PRIVATE MRAC_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  MRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(mrac_test_support PRIVATE mrac_warnings)
# count_allocations.hpp: the operator new that the zero-allocation unit tests count with.
add_library(mrac_test_alloc_counter INTERFACE)
target_include_directories(mrac_test_alloc_counter INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
