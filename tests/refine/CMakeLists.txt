# Refinement (core/refine): Jacobians, buckets, the joint LM on a synthetic room and on the
# simulated garage, map-quality figures; the pipeline step; BALM real data and its benchmark.
add_library(mapstation_refine_test_scans STATIC synthetic_scans.cpp)
target_link_libraries(mapstation_refine_test_scans PUBLIC mapstation_geometry PRIVATE mapstation_simulation)
target_compile_options(mapstation_refine_test_scans PRIVATE ${MAPSTATION_WARNINGS})

mapstation_add_test(refine_tests
  SOURCES
    jacobians_test.cpp
    bucket_grid_test.cpp
    map_quality_test.cpp
    multiview_ndt_test.cpp
  LIBS mapstation_refine mapstation_refine_test_scans)

# Real data (skipped without shared/data): the BALM keyframes and their LIO poses, loaded by the
# odometry tests' helper (tests/odometry/balm_keyframes.hpp).
mapstation_add_test(refine_balm_tests SOURCES refine_balm_test.cpp
  LIBS mapstation_refine mapstation_balm_keyframes mapstation_pipeline)

if(MAPSTATION_BUILD_BENCHMARKS)
  add_executable(refine_bench refine_balm_bench.cpp)
  target_link_libraries(refine_bench PRIVATE mapstation_refine mapstation_refine_test_scans mapstation_balm_keyframes mapstation_pipeline)
  target_compile_options(refine_bench PRIVATE ${MAPSTATION_WARNINGS})
  target_compile_definitions(refine_bench PRIVATE
    MAPSTATION_BALM_DIR="${PROJECT_SOURCE_DIR}/../shared/data/lidar/balm_realworld_30_59")
endif()

# The pipeline step adapter (core/pipeline/src/steps/refine_step.cpp, in mapstation_pipeline).
mapstation_add_test(refine_step_tests SOURCES refine_step_test.cpp
  LIBS mapstation_pipeline mapstation_refine mapstation_refine_test_scans mapstation_session mapstation_io)
target_include_directories(refine_step_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/pipeline/src)
add_dependencies(refine_step_tests mapstation)  # RefineCli runs the binary
