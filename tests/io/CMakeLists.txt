# text formats (helper B): IMU, trajectories, scan poses, pose graphs
mapstation_add_test(io_text_tests
  SOURCES text_imu_test.cpp text_trajectory_test.cpp text_scan_poses_test.cpp text_posegraph_test.cpp
  LIBS mapstation_io)
# point clouds (helper A): PCD, PLY, LAS, KITTI .bin, describe, bad and damaged input
mapstation_add_test(io_cloud_tests
  SOURCES point_cloud_roundtrip_test.cpp point_cloud_formats_test.cpp point_cloud_bad_input_test.cpp
          point_cloud_corruption_test.cpp point_cloud_real_data_test.cpp point_cloud_describe_test.cpp
  LIBS mapstation_io)
# our PCD decoder (core/io/src/pcd_body.cpp): hand-written files and corrupt LZF streams, and
# PCL as the reference (files its writer makes, every real PCD file read by pcl::PCDReader).
find_package(PCL 1.12 REQUIRED COMPONENTS common io)
mapstation_add_test(io_pcd_tests
  SOURCES point_cloud_pcd_decoder_test.cpp point_cloud_pcd_pcl_oracle_test.cpp
  LIBS mapstation_io ${PCL_LIBRARIES})
target_include_directories(io_pcd_tests PRIVATE ${PCL_INCLUDE_DIRS})
# our PLY decoder (core/io/src/ply_body.cpp): hand-made files of every type, byte order and list
# layout, their failures, and an oracle test against PCL's PLY reader (PCL-written and real files)
mapstation_add_test(io_ply_tests
  SOURCES point_cloud_ply_decoder_test.cpp point_cloud_ply_pcl_oracle_test.cpp
  LIBS mapstation_io ${PCL_LIBRARIES})
target_include_directories(io_ply_tests PRIVATE ${PCL_INCLUDE_DIRS})
# grid maps: ROS map_server YAML + image, the real maps of shared/data/gridmaps
mapstation_add_test(io_grid_tests SOURCES grid_map_test.cpp LIBS mapstation_io)
# `mapstation convert`'s core (cloud_convert.cpp): every pair of formats, options, bad input
mapstation_add_test(io_convert_tests SOURCES cloud_convert_test.cpp LIBS mapstation_io)
# LAZ (compressed LAS): our range coder, chunk codecs and container, against the laz-perf/PDAL
# files of shared/data/laz and their LAS twins, plus round trips and damaged files
mapstation_add_test(io_laz_tests
  SOURCES laz_arithmetic_test.cpp laz_real_data_test.cpp laz_roundtrip_test.cpp laz_bad_input_test.cpp
  LIBS mapstation_io)
target_include_directories(io_laz_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/io/src)
# LAZ 1.4 layered chunks (point formats 6-8: point14, rgb14, rgbnir14, byte14 v3): chunk round
# trips, damaged chunks, the PDAL COPC file against its LAS twin, writeLaz/readLaz of formats 6-8
mapstation_add_test(io_laz_layered_tests
  SOURCES laz_layered_chunk_test.cpp laz_layered_file_test.cpp
  LIBS mapstation_io)
target_include_directories(io_laz_layered_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/io/src)
target_compile_definitions(io_laz_layered_tests PRIVATE MAPSTATION_LAZ_TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tools")
if(MAPSTATION_BUILD_BENCHMARKS)
  # LAZ decode/encode points per second, 1 and 2 threads (scripts/bench laz)
  add_executable(laz_bench laz_bench.cpp)
  target_link_libraries(laz_bench PRIVATE mapstation_io)
  target_compile_options(laz_bench PRIVATE ${MAPSTATION_WARNINGS})
endif()
# laz-perf (npm laz-perf@0.0.7, run by node) as an independent reader of the LAZ files we write:
# formats 0-3 and 6-8, extra bytes, one and several chunks, empty and one-point files, writeLaz
# vs readLaz, and the real files of shared/data/laz. Skips without laz-perf (fails in CI).
mapstation_add_test(io_laz_oracle_tests
  SOURCES laz_oracle_test.cpp
  LIBS mapstation_io)
target_compile_definitions(io_laz_oracle_tests PRIVATE MAPSTATION_LAZ_TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tools")
# io::writePng, the one PNG writer (screenshots, grid pictures, masks, plans), decoded by OpenCV
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
mapstation_add_test(io_png_tests SOURCES png_writer_test.cpp LIBS mapstation_io opencv_core opencv_imgcodecs)
