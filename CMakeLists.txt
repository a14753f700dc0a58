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

set(MAPSTATION_WARNINGS -Wall -Wextra -Wno-unused-parameter)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(core)
add_subdirectory(app)

if(MAPSTATION_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
