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
option(MRAC_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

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
set(MRAC_SUBDIRS
  idl
  libs/common libs/control libs/sim libs/ident libs/can libs/drive libs/config libs/experiment libs/rt libs/dds
  libs/planning libs/safety libs/gateway libs/launch
  services
  tests
)
# A partial build (e.g. -DMRAC_ONLY="libs/common;libs/dds;tests") configures only those folders.
set(MRAC_ONLY "" CACHE STRING "Only configure these top-level folders (empty: all)")
if(MRAC_ONLY)
  set(MRAC_SUBDIRS ${MRAC_ONLY})
endif()
foreach(dir IN LISTS MRAC_SUBDIRS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Everything `cmake --install` and cpack install: `cmake --build build --target mrac_tools`.
# (Installing does not build all first: the tests are not part of the package.)
get_property(MRAC_TOOLS GLOBAL PROPERTY MRAC_INSTALLED_TOOLS)
add_custom_target(mrac_tools DEPENDS ${MRAC_TOOLS})
