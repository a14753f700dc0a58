cmake_minimum_required(VERSION 3.22)
project(MapStation VERSION 0.1.0 LANGUAGES CXX C)

# One executable (app/) over a core library split by capability (core/*), a GUI
# library (gui/) that depends on core and never the reverse.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MAPSTATION_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MAPSTATION_BUILD_BENCHMARKS "Build the benchmark executables" ON)
# CI (.ci/run exports MAPSTATION_REQUIRE_GUI=1, scripts/common.sh passes it on): a missing GUI
# dependency is a configure error, and the real-window test fails when xvfb-run or xdotool is
# missing, instead of the GUI suites quietly dropping out. The environment variable wins over the
# cache, so a build folder configured once outside CI cannot carry OFF into CI.
option(MAPSTATION_REQUIRE_GUI "Fail the configure when the GUI cannot be built" OFF)
if("$ENV{MAPSTATION_REQUIRE_GUI}" STREQUAL "1")
  set(MAPSTATION_REQUIRE_GUI ON CACHE BOOL "Fail the configure when the GUI cannot be built" FORCE)
endif()

set(MAPSTATION_WARNINGS -Wall -Wextra -Wno-unused-parameter)

# Reliability builds (see tests/reliability/README.md), each in its own build folder:
#  - MAPSTATION_SANITIZE=address;undefined: every target compiled and linked with those
#    sanitizers (gcc or clang), frame pointers kept, UBSan not recovering, so any report fails
#    the test that triggered it (.ci/run's sanitizer stage);
#  - MAPSTATION_FUZZ=ON (clang only): libFuzzer targets for every parser, built from
#    tests/reliability/fuzz with -fsanitize=fuzzer,address,undefined (scripts/fuzz).
set(MAPSTATION_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address;undefined")
option(MAPSTATION_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(MAPSTATION_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MAPSTATION_FUZZ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  if(NOT MAPSTATION_SANITIZE)
    set(MAPSTATION_SANITIZE address undefined)
  endif()
  # Libraries get the coverage instrumentation; only the fuzz executables link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(MAPSTATION_SANITIZE)
  list(JOIN MAPSTATION_SANITIZE "," _mapstation_sanitizers)
  add_compile_options(-fsanitize=${_mapstation_sanitizers} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_mapstation_sanitizers})
  message(STATUS "MapStation: sanitizers ${_mapstation_sanitizers}")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

if(MAPSTATION_FUZZ)
  # The fuzz build needs only the parsers and what the session links: common, geometry, io, mapping
  # (the session owns its grid), planning (a plan's collisions against the current grid), session
  # and recording (and configures in seconds).
  add_subdirectory(core/common)
  add_subdirectory(core/geometry)
  add_subdirectory(core/io)
  add_subdirectory(core/mapping)
  add_subdirectory(core/planning)
  add_subdirectory(core/session)
  add_subdirectory(core/recording)
  add_subdirectory(tests/reliability/fuzz)
  return()
endif()

add_subdirectory(core)
add_subdirectory(gui)
add_subdirectory(app)

if(MAPSTATION_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
