# The simulator's building blocks (worlds, ray casting, patterns, trajectory, IMU, LiDAR).
mapstation_add_test(simulation_tests
  SOURCES ray_casting_test.cpp world_test.cpp trajectory_test.cpp imu_simulator_test.cpp
          scan_pattern_test.cpp lidar_simulator_test.cpp drifted_odometry_test.cpp
  LIBS mapstation_simulation mapstation_io mapstation_evaluation)
target_compile_definitions(simulation_tests PRIVATE MAPSTATION_TEST_SOURCE_ASSETS="${PROJECT_SOURCE_DIR}/assets")
# Whole sessions written through the session and io writers, read back through their readers.
mapstation_add_test(simulation_session_tests
  SOURCES session_simulator_test.cpp
  LIBS mapstation_simulation mapstation_session mapstation_io)
