# core/posegraph: Jacobians against numeric differentiation, tiny graphs with known answers,
# planted outliers, non-PD information, bad inputs, and the smaller shared benchmark graphs.
# The large graphs and Ceres are in the benchmark (posegraph_bench), not in ctest.
add_library(mapstation_posegraph_synthetic STATIC synthetic_graphs.cpp)
target_link_libraries(mapstation_posegraph_synthetic PUBLIC mapstation_posegraph)
target_compile_options(mapstation_posegraph_synthetic PRIVATE ${MAPSTATION_WARNINGS})

mapstation_add_test(posegraph_tests
  SOURCES residuals_test.cpp optimizer_test.cpp
  LIBS mapstation_posegraph_synthetic mapstation_posegraph)
mapstation_add_test(posegraph_real_tests SOURCES real_graphs_test.cpp LIBS mapstation_posegraph mapstation_io)

# posegraph_bench: ours vs Ceres 2.1 (our own Ceres cost functors, linked here only) on every
# file of ../shared/data/posegraph; prints the configuration and one row per file, init and method.
if(MAPSTATION_BUILD_BENCHMARKS)
  find_package(Ceres 2.1 REQUIRED)
  add_executable(posegraph_bench posegraph_bench.cpp ceres_peer.cpp)
  target_link_libraries(posegraph_bench PRIVATE mapstation_posegraph mapstation_io Ceres::ceres)
  target_compile_options(posegraph_bench PRIVATE ${MAPSTATION_WARNINGS})
  target_compile_definitions(posegraph_bench PRIVATE
    MAPSTATION_POSEGRAPH_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../../shared/data/posegraph")
endif()

# The batch step adapter (in mapstation_pipeline) and the `mapstation posegraph` command line.
mapstation_add_test(posegraph_step_tests SOURCES posegraph_step_test.cpp
  LIBS mapstation_posegraph_synthetic mapstation_pipeline mapstation_posegraph mapstation_session mapstation_io)
target_include_directories(posegraph_step_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../core/pipeline/src)
add_dependencies(posegraph_step_tests mapstation)
