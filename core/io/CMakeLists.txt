# core/io: readers and writers for every file format MapStation touches.
# PCL is used only inside src/pcl_clouds.cpp (PCD and binary PLY writing); its headers never reach
# our public ones. PCD and PLY files are read by our own code (pcd_*.cpp, ply_*.cpp).
find_package(PCL 1.12 REQUIRED COMPONENTS common io)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)

add_library(mapstation_io STATIC
  src/error.cpp
  src/text_reader.cpp
  src/atomic_file.cpp
  # point clouds (helper A)
  src/point_cloud_io.cpp
  src/cloud_file_info.cpp
  src/header_scanner.cpp
  src/pcd_header.cpp
  src/pcd_body.cpp
  src/ply_header.cpp
  src/ply_body.cpp
  src/pcl_clouds.cpp
  src/ply_writer.cpp
  src/las_header.cpp
  src/las.cpp
  src/laz_arithmetic.cpp
  src/laz_items_v2.cpp
  src/laz_pointwise.cpp
  src/laz_open.cpp
  src/laz_read.cpp
  src/laz_write.cpp
  # LAZ 1.4 layered items (formats 6-8)
  src/laz_layered.cpp
  src/laz_point14.cpp
  src/laz_rgb14.cpp
  src/laz_byte14.cpp
  src/kitti_bin.cpp
  src/cloud_convert.cpp
  # text formats (helper B)
  src/text_format_support.cpp
  src/imu_io.cpp
  src/trajectory_io.cpp
  src/scan_poses_io.cpp
  src/posegraph_io.cpp
  # grid maps (ROS map_server YAML + PGM/PNG, decoded with OpenCV)
  src/grid_map_io.cpp
  src/nogo_mask_io.cpp
  src/image_header.cpp
  src/png_writer.cpp
)
target_include_directories(mapstation_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_io PUBLIC mapstation_geometry)
target_compile_options(mapstation_io PRIVATE ${MAPSTATION_WARNINGS})
# PCL stays private: only pcl_clouds.cpp includes it, and only pcl_common + pcl_io are linked.
target_include_directories(mapstation_io PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(mapstation_io PRIVATE ${PCL_LIBRARIES})
# OpenCV decodes grid-map images (grid_map_io.cpp) and no-go masks (nogo_mask_io.cpp), and encodes
# PNGs in png_writer.cpp only.
target_link_libraries(mapstation_io PRIVATE opencv_core opencv_imgcodecs)
