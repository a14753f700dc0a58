# text formats (helper B): IMU, trajectories, scan poses, pose graphs
mapstation_add_test(io_text_tests
  SOURCES text_imu_test.cpp text_trajectory_test.cpp text_scan_poses_test.cpp text_posegraph_test.cpp
  LIBS mapstation_io)
# point clouds (helper A): PCD, PLY, LAS, KITTI .bin, describe, bad and damaged input
mapstation_add_test(io_cloud_tests
  SOURCES point_cloud_roundtrip_test.cpp point_cloud_formats_test.cpp point_cloud_bad_input_test.cpp
          point_cloud_corruption_test.cpp point_cloud_real_data_test.cpp point_cloud_describe_test.cpp
  LIBS mapstation_io)
# grid maps: ROS map_server YAML + image, the real maps of shared/data/gridmaps
mapstation_add_test(io_grid_tests SOURCES grid_map_test.cpp LIBS mapstation_io)
