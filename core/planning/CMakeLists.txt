# core/planning: coverage path planning (configuration space, polygonization, boustrophedon
# decomposition + Reeb graph, per-cell sweeps, E-GTSP memetic order, rest-to-rest time model).
# OpenCV (contours, distance transform, drawing, PNG) is used only inside the .cpp files.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(mapstation_planning STATIC
  src/time_model.cpp
  src/grid_distance.cpp
  src/configuration_space.cpp
  src/polygonization.cpp
  src/boustrophedon_decomposition.cpp
  src/grid_paths.cpp
  src/grid_jump_search.cpp
  src/corner_rounding.cpp
  src/ramped_uturn.cpp
  src/cell_sweeps.cpp
  src/sweep_candidates.cpp
  src/gtsp_memetic.cpp
  src/coverage_check.cpp
  src/uncovered_area.cpp
  src/free_box.cpp
  src/working_grid.cpp
  src/coverage_plan_options.cpp
  src/coverage_planner.cpp
  src/plan_output.cpp
  src/transfer_estimator.cpp
  src/plan_run_summary.cpp
)
target_include_directories(mapstation_planning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_planning PUBLIC mapstation_geometry Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(mapstation_planning PRIVATE ${MAPSTATION_WARNINGS})
target_link_libraries(mapstation_planning PRIVATE mapstation_io opencv_core opencv_imgproc opencv_imgcodecs)
# Progress / iterations / cancel and the shared result vocabulary (core/common).
target_link_libraries(mapstation_planning PUBLIC mapstation_common)
