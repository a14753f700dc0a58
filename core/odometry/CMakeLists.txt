# core/odometry: LiDAR-inertial odometry (FAST-LIO style iterated Kalman filter) and LiDAR-only odometry (constant velocity + deskew + scan-to-map point-to-plane ICP
# against a bounded voxel hash map). Plain Eigen/std types in the API; TBB only inside the ICP.
find_package(TBB REQUIRED)

add_library(mapstation_odometry STATIC
  src/lidar_odometry_options.cpp
  src/voxel_hash_map.cpp
  src/scan_preprocessing.cpp
  src/adaptive_threshold.cpp
  src/icp_residuals.cpp
  src/scan_to_map_icp.cpp
  src/lidar_odometry.cpp
  src/imu_propagation.cpp
  src/imu_initializer.cpp
  src/lio_options.cpp
  src/lidar_inertial_odometry.cpp
  src/continuous_scan_alignment.cpp
)
target_include_directories(mapstation_odometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_odometry PUBLIC mapstation_geometry PRIVATE mapstation_registration TBB::tbb)
target_compile_options(mapstation_odometry PRIVATE ${MAPSTATION_WARNINGS})

# Progress / iterations / cancel and the shared result vocabulary (core/common).
target_link_libraries(mapstation_odometry PUBLIC mapstation_common)
