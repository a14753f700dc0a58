# Trajectory evaluation: synthetic ground truth with known transforms/drift, and the KITTI 00
# regression against the devkit's and evo's numbers (shared/data/lidar/evo_kitti00).
mapstation_add_test(evaluation_tests
  SOURCES
    error_statistics_test.cpp
    association_test.cpp
    alignment_test.cpp
    relative_error_test.cpp
    kitti_drift_test.cpp
    trajectory_evaluation_test.cpp
    evaluation_report_test.cpp
    kitti00_reference_test.cpp
  LIBS mapstation_evaluation mapstation_io nlohmann_json::nlohmann_json)

# The `mapstation eval` command run as a user would run it (needs the whole executable).
mapstation_add_test(eval_cli_tests
  SOURCES eval_cli_test.cpp
  LIBS mapstation_geometry nlohmann_json::nlohmann_json)
add_dependencies(eval_cli_tests mapstation)
