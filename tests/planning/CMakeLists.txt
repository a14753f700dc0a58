# Coverage planning: time model against hand-computed values, tiny hand-made maps with known
# plans, coverage and collision checks, determinism for a seed, bad inputs; the step and the CLI.
mapstation_add_test(planning_tests
  SOURCES
    time_model_test.cpp
    decomposition_test.cpp
    gtsp_memetic_test.cpp
    coverage_planner_test.cpp
    planner_variants_test.cpp
    lane_merging_test.cpp
    corner_rounding_test.cpp
    ramped_uturn_test.cpp
    plan_speed_test.cpp
    working_grid_test.cpp
    grid_paths_test.cpp
  LIBS mapstation_planning mapstation_io)

if(MAPSTATION_BUILD_BENCHMARKS)
  add_executable(planning_bench planning_bench.cpp)
  target_link_libraries(planning_bench PRIVATE mapstation_planning mapstation_io)
  target_compile_options(planning_bench PRIVATE ${MAPSTATION_WARNINGS})
  target_compile_definitions(planning_bench PRIVATE
    MAPSTATION_GRIDMAPS_DIR="${PROJECT_SOURCE_DIR}/../shared/data/gridmaps")
endif()

# The step adapter (core/pipeline/src/steps/plan_step.cpp, in mapstation_pipeline) and the CLI.
mapstation_add_test(plan_step_tests SOURCES plan_step_test.cpp
  LIBS mapstation_pipeline mapstation_planning mapstation_mapping mapstation_session mapstation_io)
target_include_directories(plan_step_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/pipeline/src)
mapstation_add_test(plan_cli_tests SOURCES plan_cli_test.cpp LIBS mapstation_planning mapstation_io)
add_dependencies(plan_cli_tests mapstation)
