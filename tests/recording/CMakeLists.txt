# core/recording: the message decoders on hand-made ROS 1 / CDR bytes, and the ROS 1 bag reader
# on bags written by the rosbag Python package Debian ships (write_ros1_bags.py, run with
# /usr/bin/python3; skipped without it, failed under MAPSTATION_REQUIRE_SHARED=1).
mapstation_add_test(recording_ros1_tests
  SOURCES message_decoder_test.cpp ros1_bag_test.cpp
  LIBS mapstation_recording nlohmann_json::nlohmann_json)
target_compile_definitions(recording_ros1_tests PRIVATE ROS1_BAG_WRITER="${CMAKE_CURRENT_SOURCE_DIR}/write_ros1_bags.py")

# ROS 2 bags (SQLite3 and MCAP) at the container level and end to end through the decoders, and
# the MCAP conformance files; the bags are written by write_ros2_bags.py (/usr/bin/python3,
# standard library only).
mapstation_add_test(recording_ros2_tests
  SOURCES mcap_conformance_test.cpp ros2_bag_test.cpp
  LIBS mapstation_recording nlohmann_json::nlohmann_json)
# The record-level MCAP reader is private to the library; its test reaches it directly.
target_include_directories(recording_ros2_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/recording/src)
target_compile_definitions(recording_ros2_tests PRIVATE
  MAPSTATION_ROS2_BAG_WRITER="${CMAKE_CURRENT_SOURCE_DIR}/write_ros2_bags.py"
  MAPSTATION_MCAP_CONFORMANCE_REBUILDER="${CMAKE_CURRENT_SOURCE_DIR}/rebuild_mcap_conformance.py")

# bag_read_bench (scripts/bench bags): reading + decoding speed of ROS 1, MCAP and SQLite3 bags
# written by the test writers (write_bench_bags.py, /usr/bin/python3).
if(MAPSTATION_BUILD_BENCHMARKS)
  add_executable(bag_read_bench bag_read_bench.cpp)
  target_link_libraries(bag_read_bench PRIVATE mapstation_recording)
  target_compile_options(bag_read_bench PRIVATE ${MAPSTATION_WARNINGS})
  target_compile_definitions(bag_read_bench PRIVATE
    MAPSTATION_BENCH_BAG_WRITER="${CMAKE_CURRENT_SOURCE_DIR}/write_bench_bags.py")
endif()
