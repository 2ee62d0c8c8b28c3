cmake_minimum_required(VERSION 3.25)
project(mrac_arm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(MRAC_STRICT "Treat warnings as errors in our own code" OFF)
option(MRAC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MRAC_SANITIZE_THREAD "Build with ThreadSanitizer (where threads meet: rt, dds, services)" OFF)
option(MRAC_BUILD_TESTS "Build the test suite" ON)
option(MRAC_BUILD_BENCHMARKS "Build the Google Benchmark targets (with MRAC_BUILD_TESTS)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(MracDependencies)
include(MracTargets)
include(MracIdl)
include(MracInstall)

if(MRAC_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

# Folders follow the data flow (see docs/architecture.md); each one is one idea.
foreach(dir IN ITEMS
    idl
    libs/common libs/control libs/sim libs/ident libs/can libs/drive libs/drive_sim libs/config libs/experiment
    libs/rt libs/dds libs/planning libs/safety libs/gateway libs/launch
    services)
  add_subdirectory(${dir})
endforeach()
# The tests and the benchmarks (tests/unit/*/): both need MRAC_BUILD_TESTS.
if(MRAC_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# Everything `cmake --install` and cpack install: `cmake --build build --target mrac_tools`.
# (Installing does not build all first: the tests are not part of the package.)
get_property(MRAC_TOOLS GLOBAL PROPERTY MRAC_INSTALLED_TOOLS)
add_custom_target(mrac_tools DEPENDS ${MRAC_TOOLS})
