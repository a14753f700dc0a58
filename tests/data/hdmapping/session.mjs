{
  "Session Settings": {
    "offset_x": 500000.0,
    "offset_y": 5800000.0,
    "offset_z": 100.0,
    "offset_to_apply_x": 0.0,
    "offset_to_apply_y": 0.0,
    "offset_to_apply_z": 0.0,
    "folder_name": "C:\\mandeye\\run1\\lidar_odometry_result_0",
    "out_folder_name": "C:\\mandeye\\run1\\lidar_odometry_result_0\\out",
    "poses_file_name": "C:\\mandeye\\run1\\lidar_odometry_result_0\\poses.reg",
    "initial_poses_file_name": "C:\\mandeye\\run1\\lidar_odometry_result_0\\initial_poses.reg",
    "out_poses_file_name": "",
    "ground_truth": false,
    "exporting_software_version": "0.85.0"
  },
  "loop_closure_edges": [
    {
      "px": 0.5, "py": -0.25, "pz": 0.125,
      "om": 0.01, "fi": -0.02, "ka": 1.5,
      "w_px": 1000000.0, "w_py": 1000000.0, "w_pz": 1000000.0,
      "w_om": 1000000.0, "w_fi": 1000000.0, "w_ka": 1000000.0,
      "index_from": 0, "index_to": 2,
      "is_fixed_px": false, "is_fixed_py": false, "is_fixed_pz": false,
      "is_fixed_om": false, "is_fixed_fi": false, "is_fixed_ka": false
    },
    {
      "px": -1.0, "py": 2.0, "pz": 0.0,
      "om": 0.0, "fi": 0.0, "ka": -0.5,
      "w_px": 1.0, "w_py": 2.0, "w_pz": 3.0,
      "w_om": 4.0, "w_fi": 5.0, "w_ka": 6.0,
      "index_from": 1, "index_to": 2
    }
  ],
  "laz_file_names": [
    {"file_name": "C:\\mandeye\\run1\\lidar_odometry_result_0\\scan_lio_0.laz", "fuse_inclination_from_IMU": false,
     "fixed_x": true, "fixed_y": true, "fixed_z": true, "fixed_om": true, "fixed_fi": true, "fixed_ka": true},
    {"file_name": "/home/operator/run1/scan_lio_1.laz", "fuse_inclination_from_IMU": false,
     "fixed_x": false, "fixed_y": false, "fixed_z": false, "fixed_om": false, "fixed_fi": false, "fixed_ka": false},
    {"file_name": "scan_lio_2.laz", "fuse_inclination_from_IMU": true,
     "fixed_x": false, "fixed_y": false, "fixed_z": false, "fixed_om": false, "fixed_fi": false, "fixed_ka": false}
  ],
  "ground_control_points": [
    {"name": "GCP1", "x": 12.5, "y": -3.0, "z": 0.5, "sigma_x": 0.01, "sigma_y": 0.01, "sigma_z": 0.02,
     "lidar_height_above_ground": 1.2, "index_to_node_inner": 4, "index_to_node_outer": 5}
  ],
  "control_points": []
}
