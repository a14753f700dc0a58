# Registration: residual Jacobians, preprocessing, ICP / point-to-plane ICP / NDT on a simulated
# garage scan with known transforms, degenerate inputs, thread determinism, the loop proposal,
# the loops step and the register command.
mapstation_add_test(registration_tests
  SOURCES
    garage_scan.cpp
    residuals_test.cpp
    preprocessing_test.cpp
    registration_accuracy_test.cpp
    degenerate_input_test.cpp
    determinism_test.cpp
    loop_candidates_test.cpp
    loop_verification_test.cpp
    transform_file_test.cpp
  LIBS mapstation_registration mapstation_simulation mapstation_io)

# Real data (skipped without shared/data): the small_gicp pair against its reference; convergence
# from perturbed guesses on the KITTI pair, BALM and hku_mb keyframes (real_pairs.cpp).
mapstation_add_test(registration_real_data_tests SOURCES real_pair_test.cpp convergence_real_data_test.cpp real_pairs.cpp
  LIBS mapstation_registration mapstation_io TIMEOUT 600)

# Scan Context place recognition: descriptor invariances and the query on simulated garage scans;
# on the real Livox keyframes of hku_mb_keyframes (skipped without shared/data), precision and
# recall against the SC-PGO poses from offset odometry.
mapstation_add_test(place_recognition_tests
  SOURCES
    garage_scan.cpp
    scan_context_test.cpp
    place_recognition_test.cpp
    place_recognition_real_data_test.cpp
  LIBS mapstation_registration mapstation_simulation mapstation_io)

# The pipeline step adapter (core/pipeline/src/steps/loops_step.cpp) and `mapstation register`.
mapstation_add_test(loops_step_tests SOURCES loops_step_test.cpp garage_scan.cpp
  LIBS mapstation_pipeline mapstation_registration mapstation_simulation mapstation_session mapstation_io)
target_include_directories(loops_step_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/pipeline/src)
add_dependencies(loops_step_tests mapstation)

if(MAPSTATION_BUILD_BENCHMARKS)
  # PCL only in pcl_peers.cpp (one translation unit), so the benchmark itself compiles fast.
  find_package(PCL 1.12 REQUIRED COMPONENTS common io filters features kdtree search registration)
  add_library(mapstation_pcl_peers STATIC pcl_peers.cpp)
  target_include_directories(mapstation_pcl_peers PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(mapstation_pcl_peers PRIVATE ${PCL_DEFINITIONS})
  target_link_libraries(mapstation_pcl_peers PUBLIC mapstation_geometry PRIVATE ${PCL_LIBRARIES})
  add_executable(registration_bench registration_bench.cpp)
  target_link_libraries(registration_bench PRIVATE mapstation_pcl_peers mapstation_registration mapstation_io)
  target_compile_options(registration_bench PRIVATE ${MAPSTATION_WARNINGS})
  target_compile_definitions(registration_bench PRIVATE MAPSTATION_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  # Convergence from perturbed guesses on real pairs, ours and PCL's (issue 20).
  add_executable(registration_convergence_bench registration_convergence_bench.cpp real_pairs.cpp)
  target_link_libraries(registration_convergence_bench PRIVATE mapstation_pcl_peers mapstation_registration mapstation_io)
  target_compile_options(registration_convergence_bench PRIVATE ${MAPSTATION_WARNINGS})
  target_compile_definitions(registration_convergence_bench PRIVATE
    MAPSTATION_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
endif()
