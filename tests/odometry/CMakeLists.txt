# Odometry: components (map, preprocessing, residual Jacobians, ICP, options) and end-to-end runs on
# synthetic ray-cast scans with a known trajectory.
mapstation_add_test(odometry_tests
  SOURCES
    synthetic_lidar_world.cpp
    voxel_hash_map_test.cpp
    scan_preprocessing_test.cpp
    scan_to_map_icp_test.cpp
    lidar_odometry_options_test.cpp
    degenerate_scans_test.cpp
    lidar_odometry_test.cpp
    imu_propagation_test.cpp
    lio_imu_buffer_test.cpp
    newer_college_deskew_test.cpp
  LIBS mapstation_odometry mapstation_io mapstation_evaluation)

# Real data (skipped without shared/data): the BALM keyframes and their LIO poses.
add_library(mapstation_balm_keyframes STATIC balm_keyframes.cpp)
target_link_libraries(mapstation_balm_keyframes PUBLIC mapstation_odometry mapstation_io mapstation_evaluation)
target_compile_options(mapstation_balm_keyframes PRIVATE ${MAPSTATION_WARNINGS})
target_include_directories(mapstation_balm_keyframes PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
mapstation_add_test(odometry_balm_tests SOURCES balm_odometry_test.cpp LIBS mapstation_balm_keyframes)

# Real keyframe sequences as SLAM systems export them (Scans/*.pcd, times.txt, KITTI poses).
add_library(mapstation_keyframe_sequence STATIC keyframe_sequence.cpp)
target_link_libraries(mapstation_keyframe_sequence PUBLIC mapstation_odometry mapstation_io mapstation_evaluation
  mapstation_registration mapstation_session)
target_compile_options(mapstation_keyframe_sequence PRIVATE ${MAPSTATION_WARNINGS})
target_include_directories(mapstation_keyframe_sequence PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
mapstation_add_test(odometry_keyframes_tests SOURCES keyframes_odometry_test.cpp
  LIBS mapstation_keyframe_sequence mapstation_pipeline TIMEOUT 1200)
target_include_directories(odometry_keyframes_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/pipeline/src)

# Runs either mode over a session written by `mapstation simulate` and scores it (tests + bench).
add_library(mapstation_simulated_session_run STATIC simulated_session_run.cpp)
target_link_libraries(mapstation_simulated_session_run PUBLIC mapstation_odometry mapstation_io mapstation_session
  mapstation_evaluation mapstation_pipeline)
target_include_directories(mapstation_simulated_session_run PUBLIC ${PROJECT_SOURCE_DIR}/core/pipeline/src)
target_compile_options(mapstation_simulated_session_run PRIVATE ${MAPSTATION_WARNINGS})
target_include_directories(mapstation_simulated_session_run PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

# The LiDAR-inertial odometry (and the LiDAR-only mode) on short sessions simulated in-process.
mapstation_add_test(odometry_lio_tests SOURCES lidar_inertial_odometry_test.cpp
  LIBS mapstation_simulated_session_run mapstation_simulation)

if(MAPSTATION_BUILD_BENCHMARKS)
  # Both modes on simulated garage sessions (Avia, Mid-360, spinning 32 with IMU; Avia LiDAR-only)
  # and the LiDAR-only mode on the BALM keyframes.
  add_executable(odometry_bench odometry_bench.cpp)
  target_link_libraries(odometry_bench PRIVATE mapstation_simulated_session_run mapstation_balm_keyframes
    mapstation_simulation)
  target_compile_options(odometry_bench PRIVATE ${MAPSTATION_WARNINGS})
  target_compile_definitions(odometry_bench PRIVATE
    MAPSTATION_BALM_DIR="${PROJECT_SOURCE_DIR}/../shared/data/lidar/balm_realworld_30_59")
  add_executable(odometry_keyframes_bench keyframes_bench.cpp)
  target_link_libraries(odometry_keyframes_bench PRIVATE mapstation_keyframe_sequence mapstation_pipeline)
  target_include_directories(odometry_keyframes_bench PRIVATE ${PROJECT_SOURCE_DIR}/core/pipeline/src)
  target_compile_options(odometry_keyframes_bench PRIVATE ${MAPSTATION_WARNINGS})
  target_compile_definitions(odometry_keyframes_bench PRIVATE
    MAPSTATION_HKU_DIR="${PROJECT_SOURCE_DIR}/../shared/data/lidar/hku_mb_keyframes")
  add_executable(odometry_balm_bench balm_odometry_bench.cpp)
  target_link_libraries(odometry_balm_bench PRIVATE mapstation_balm_keyframes)
  target_compile_options(odometry_balm_bench PRIVATE ${MAPSTATION_WARNINGS})
  target_compile_definitions(odometry_balm_bench PRIVATE
    MAPSTATION_BALM_DIR="${PROJECT_SOURCE_DIR}/../shared/data/lidar/balm_realworld_30_59")
endif()

# The pipeline step adapter (core/pipeline/src/steps/odometry_step.cpp, in mapstation_pipeline).
mapstation_add_test(odometry_step_tests SOURCES odometry_step_test.cpp synthetic_lidar_world.cpp
  LIBS mapstation_pipeline mapstation_odometry mapstation_session mapstation_io mapstation_simulation)
target_include_directories(odometry_step_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/pipeline/src)

# The shipped step on a 60 s fast-turn drive: LIO beats LiDAR-only by a stated margin, and
# threaded runs give bit-identical poses to serial ones.
mapstation_add_test(odometry_imu_benefit_tests SOURCES imu_benefit_test.cpp
  LIBS mapstation_pipeline mapstation_odometry mapstation_session mapstation_io mapstation_evaluation
  mapstation_simulation TIMEOUT 1200)
target_include_directories(odometry_imu_benefit_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/pipeline/src)
