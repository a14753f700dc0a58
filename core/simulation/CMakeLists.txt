# core/simulation: the built-in simulated mapping session (worlds from assets/, ray-cast LiDAR
# patterns, IMU, ground truth). Scans run in parallel through TBB.
find_package(TBB REQUIRED)

add_library(mapstation_simulation STATIC
  src/random.cpp
  src/json_object.cpp
  src/primitives.cpp
  src/world.cpp
  src/ray_caster.cpp
  src/closed_path.cpp
  src/trajectory.cpp
  src/scan_pattern.cpp
  src/imu_simulator.cpp
  src/lidar_simulator.cpp
  src/scenario.cpp
  src/session_simulator.cpp
  src/drifted_odometry.cpp
)
target_include_directories(mapstation_simulation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_simulation
  PUBLIC mapstation_geometry nlohmann_json::nlohmann_json
  PRIVATE mapstation_session mapstation_io TBB::tbb)
# Assets are found at run time in the source tree unless --assets / MAPSTATION_ASSETS say otherwise.
target_compile_definitions(mapstation_simulation PRIVATE MAPSTATION_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
target_compile_options(mapstation_simulation PRIVATE ${MAPSTATION_WARNINGS})
# Progress / iterations / cancel and the shared result vocabulary (core/common).
target_link_libraries(mapstation_simulation PUBLIC mapstation_common)
