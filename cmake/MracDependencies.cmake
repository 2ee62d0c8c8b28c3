# Every dependency comes from a Debian 12 package. A missing one stops the
# configure step with the apt command that installs it.

function(mrac_require found package_name apt_packages)
  if(NOT ${found})
    message(FATAL_ERROR
      "mrac-arm: ${package_name} was not found.\n"
      "Install it with: sudo apt-get install ${apt_packages}\n"
      "(deploy/test.sh and deploy/demo.sh install every dependency for you.)")
  endif()
endfunction()

find_package(Threads REQUIRED)

find_package(fastcdr QUIET)
mrac_require(fastcdr_FOUND "Fast CDR" "libfastcdr-dev")
find_package(fastrtps 2.9 QUIET)
mrac_require(fastrtps_FOUND "Fast DDS 2.9 (fastrtps)" "libfastrtps-dev")

find_program(MRAC_FASTDDSGEN fastddsgen)
mrac_require(MRAC_FASTDDSGEN "fastddsgen (IDL code generator)" "fastddsgen")

find_package(Eigen3 3.4 QUIET NO_MODULE)
mrac_require(Eigen3_FOUND "Eigen 3.4" "libeigen3-dev")
find_package(spdlog QUIET)
mrac_require(spdlog_FOUND "spdlog" "libspdlog-dev")
find_package(yaml-cpp QUIET)
mrac_require(yaml-cpp_FOUND "yaml-cpp" "libyaml-cpp-dev")
find_package(CLI11 QUIET)
mrac_require(CLI11_FOUND "CLI11" "libcli11-dev")

if(MRAC_BUILD_TESTS)
  find_package(GTest QUIET)
  mrac_require(GTest_FOUND "GoogleTest" "libgtest-dev libgmock-dev")
endif()
if(MRAC_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  mrac_require(benchmark_FOUND "Google Benchmark" "libbenchmark-dev")
endif()
