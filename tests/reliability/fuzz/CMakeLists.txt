# libFuzzer targets, one executable per parser (fuzz_<name>), configured by scripts/fuzz with
# clang-14 and MAPSTATION_FUZZ=ON (the top-level CMakeLists adds the sanitizer flags).
add_library(mapstation_fuzz_targets STATIC fuzz_targets.cpp)
target_include_directories(mapstation_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mapstation_fuzz_targets PUBLIC mapstation_io mapstation_session mapstation_recording)
# The MCAP target reaches the record-level reader, private to core/recording.
target_include_directories(mapstation_fuzz_targets PRIVATE ${PROJECT_SOURCE_DIR}/core/recording/src)
target_compile_options(mapstation_fuzz_targets PRIVATE ${MAPSTATION_WARNINGS})

# Keep in step with targets() in fuzz_targets.cpp.
set(MAPSTATION_FUZZ_TARGETS las laz kitti_bin pcd ply imu trajectory scan_poses posegraph session_json hdmapping grid_map mcap
  ros2_sqlite rosbag1 ros_message)
foreach(name IN LISTS MAPSTATION_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_main.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE MAPSTATION_FUZZ_TARGET="${name}")
  target_link_libraries(fuzz_${name} PRIVATE mapstation_fuzz_targets)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
list(TRANSFORM MAPSTATION_FUZZ_TARGETS PREPEND fuzz_ OUTPUT_VARIABLE _fuzz_executables)
add_custom_target(fuzzers DEPENDS ${_fuzz_executables} fuzz_seeds)

# Writes small valid files of every format with our writers (the seed corpus besides the
# real data); scripts/fuzz runs it.
add_executable(fuzz_seeds fuzz_seeds.cpp ros_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE mapstation_fuzz_targets)
