# core/evaluation: trajectory metrics (association, Umeyama alignment, ATE, RPE, KITTI drift) on
# geometry::Trajectory values, plus text/JSON reports. Files are read by the callers (io/).
add_library(mapstation_evaluation STATIC
  src/error_statistics.cpp
  src/path_length.cpp
  src/association.cpp
  src/alignment.cpp
  src/absolute_error.cpp
  src/relative_error.cpp
  src/kitti_drift.cpp
  src/trajectory_evaluation.cpp
  src/evaluation_table.cpp
  src/evaluation_json.cpp
)
target_include_directories(mapstation_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_evaluation
  PUBLIC mapstation_geometry mapstation_io
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(mapstation_evaluation PRIVATE ${MAPSTATION_WARNINGS})
