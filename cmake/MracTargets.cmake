# Warning flags for our own code only; generated IDL code is a SYSTEM include.
add_library(mrac_warnings INTERFACE)
target_compile_options(mrac_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wnon-virtual-dtor
  $<$<BOOL:${MRAC_STRICT}>:-Werror>
  # GCC 12 reports -Wrestrict falsely on `"literal" + std::string` in optimised builds
  # (GCC bug 105651); it stays a warning, not an error.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-error=restrict>)

if(MRAC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MRAC_SANITIZE_THREAD)
  if(MRAC_SANITIZE)
    message(FATAL_ERROR "MRAC_SANITIZE and MRAC_SANITIZE_THREAD cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# mrac_add_library(<name> [SOURCES ...] [DEPS ...])
# A library named mrac_<name> with its public headers under include/mrac/<name>/.
function(mrac_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target mrac_${name})
  if(ARG_SOURCES)
    add_library(${target} STATIC ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE mrac_warnings ${ARG_PRIVATE_DEPS})
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
  endif()
endfunction()

# mrac_add_executable(<target> OUTPUT <file name in bin/> SOURCES ... DEPS ...)
# A tool with an OUTPUT name (mrac-*) is installed to bin/, in the install component of its
# target's name (cmake --install build --component mrac_launcher installs that one).
function(mrac_add_executable target)
  cmake_parse_arguments(ARG "" "OUTPUT" "SOURCES;DEPS" ${ARGN})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE mrac_warnings ${ARG_DEPS})
  if(ARG_OUTPUT)
    set_target_properties(${target} PROPERTIES OUTPUT_NAME ${ARG_OUTPUT})
    install(TARGETS ${target} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ${target})
    set_property(GLOBAL APPEND PROPERTY MRAC_INSTALLED_TOOLS ${target})
  endif()
endfunction()

# The kinds of test: every test carries exactly one, feature labels (multihost, standby,
# interop, ...) come on top. unit: pure, no sleeps, no processes, no sockets; dds: in-process
# with real DDS participants; integration: real processes on loopback; fault: injected faults;
# perf: timing and allocation budgets.
set(MRAC_TEST_KINDS unit dds integration fault perf)

# Fails the configure step unless <labels> hold exactly one of MRAC_TEST_KINDS.
function(mrac_check_test_kind name labels)
  set(kinds "")
  foreach(label IN LISTS labels)
    if(label IN_LIST MRAC_TEST_KINDS)
      list(APPEND kinds ${label})
    endif()
  endforeach()
  list(LENGTH kinds n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR
      "mrac-arm: test ${name} has labels '${labels}': it needs exactly one kind of ${MRAC_TEST_KINDS}")
  endif()
endfunction()

# mrac_add_test(<name> SOURCES ... [DEPS ...] [LABELS ...] [TIMEOUT s] [RUN_SERIAL])
# One GoogleTest executable; its tests are discovered when ctest runs. LABELS: one kind
# (default unit) and any feature labels. RUN_SERIAL keeps timing-sensitive tests (real-time
# deadlines) from sharing the 2 cores with other tests.
function(mrac_add_test name)
  cmake_parse_arguments(ARG "RUN_SERIAL" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  mrac_check_test_kind(${name} "${ARG_LABELS}")
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE mrac_warnings ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    MRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MRAC_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  set(serial FALSE)
  if(ARG_RUN_SERIAL)
    set(serial TRUE)
  endif()
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} RUN_SERIAL ${serial})
  # gtest_discover_tests flattens a list-valued property (only the first label would survive):
  # set the labels with a script that ctest runs after discovery instead.
  set(script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE "${script}"
    "foreach(t IN LISTS ${name}_TESTS)\n"
    "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${ARG_LABELS}\")\n"
    "endforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${script}")
endfunction()

# mrac_add_benchmark(<name> SOURCES ... DEPS ...)
function(mrac_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(NOT MRAC_BUILD_BENCHMARKS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE mrac_warnings ${ARG_DEPS} benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE MRAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
