# core/recording: robot recordings (ROS 1 bags, ROS 2 bags in SQLite3 or MCAP storage) read by
# our own code, and the decoding of their LiDAR and IMU messages from the stored definitions.
# Compression and SQLite stay private: bz2 / lz4 (ROS 1 chunks), zstd / lz4 (MCAP chunks), sqlite3.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MAPSTATION_RECORDING_DEPS REQUIRED IMPORTED_TARGET liblz4 libzstd sqlite3)
find_package(BZip2 REQUIRED)

add_library(mapstation_recording STATIC
  src/bag.cpp
  src/ros1_bag.cpp
  src/ros1_records.cpp
  src/ros1_chunk.cpp
  src/ros1_file.cpp
  src/ros1_index.cpp
  src/mcap_bag.cpp
  src/mcap_records.cpp
  src/mcap_record_parsers.cpp
  src/mcap_chunk_decompress.cpp
  src/mcap_summary.cpp
  src/mcap_sources.cpp
  src/sqlite_bag.cpp
  src/messages.cpp
  src/message_definition.cpp
  src/builtin_definitions.cpp
  src/serialized_reader.cpp
  src/message_value.cpp
  src/pointcloud2_converter.cpp
  src/livox_converter.cpp
  src/imu_converter.cpp
)
target_include_directories(mapstation_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_recording PUBLIC mapstation_io mapstation_geometry)
target_link_libraries(mapstation_recording PRIVATE PkgConfig::MAPSTATION_RECORDING_DEPS BZip2::BZip2)
target_compile_options(mapstation_recording PRIVATE ${MAPSTATION_WARNINGS})
