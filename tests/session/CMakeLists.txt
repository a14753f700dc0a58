# core/session: model, JSON, store, commands, HDMapping import, new-session assembly.
mapstation_add_test(session_tests
  SOURCES session_model_test.cpp session_json_test.cpp session_store_test.cpp command_test.cpp
          hdmapping_test.cpp new_session_test.cpp new_session_odometry_test.cpp odometry_edges_test.cpp
          autosave_test.cpp session_document_test.cpp
  LIBS mapstation_session)

# `mapstation new` end to end: runs the built binary (kept apart so the core tests do not wait for
# the whole application to build).
mapstation_add_test(session_cli_tests SOURCES cmd_new_test.cpp LIBS mapstation_session)
add_dependencies(session_cli_tests mapstation)

# `mapstation new --bag` on ROS 1 bags written by python3-rosbag from a simulated drive
# (write_drive_bag.py) and ROS 2 MCAP / SQLite3 bags (write_drive_ros2_bag.py), then --batch on
# the result (about 70 s; the ROS 1 cases skip without /usr/bin/python3 with rosbag).
mapstation_add_test(bag_session_cli_tests SOURCES bag_session_cli_test.cpp
  LIBS mapstation_session mapstation_io nlohmann_json::nlohmann_json TIMEOUT 1200)
target_compile_definitions(bag_session_cli_tests PRIVATE MAPSTATION_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(bag_session_cli_tests mapstation)
# An HDMapping session with LAZ scans (written by our LAZ writer) through `new --hdmapping`, the
# whole --batch pipeline and `export --map` to .laz (about 10 s).
mapstation_add_test(hdmapping_session_cli_tests SOURCES hdmapping_laz_cli_test.cpp
  LIBS mapstation_session mapstation_io nlohmann_json::nlohmann_json TIMEOUT 600)
add_dependencies(hdmapping_session_cli_tests mapstation)
# Plan staleness (#18): the plan step's grid fingerprint and the collision recheck after an edit.
mapstation_add_test(plan_staleness_tests SOURCES plan_staleness_test.cpp LIBS mapstation_session mapstation_pipeline)
# Recovery as an undoable change, and opening session.json.bak (#18).
mapstation_add_test(session_recovery_tests SOURCES session_recovery_test.cpp LIBS mapstation_session)

# Crop edits (point_deletions.hpp): JSON, the Command, and the export and flatten honouring them.
mapstation_add_test(point_deletion_tests SOURCES point_deletions_test.cpp LIBS mapstation_session mapstation_pipeline)
# The same through `mapstation export` (exit 1 on a malformed record).
mapstation_add_test(point_deletion_cli_tests SOURCES point_deletions_cli_test.cpp LIBS mapstation_session mapstation_io)
add_dependencies(point_deletion_cli_tests mapstation)
# Crop edits honoured by the steps (#18): odometry, loops, align and refine on a scan whose
# outlier cluster was deleted give the result of the scan without it (synthetic room sweeps and
# simulated garage scans, the odometry's and the registration tests' helpers).
mapstation_add_test(point_deletion_steps_tests
  SOURCES point_deletion_steps_test.cpp ${PROJECT_SOURCE_DIR}/tests/odometry/synthetic_lidar_world.cpp
          ${PROJECT_SOURCE_DIR}/tests/registration/garage_scan.cpp
  LIBS mapstation_pipeline mapstation_registration mapstation_simulation mapstation_session mapstation_io)
target_include_directories(point_deletion_steps_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/odometry
                           ${PROJECT_SOURCE_DIR}/tests/registration)
