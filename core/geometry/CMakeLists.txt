add_library(mapstation_geometry STATIC
  src/rotation.cpp
  src/se3.cpp
  src/se2.cpp
  src/point_cloud.cpp
  src/occupancy_grid.cpp
  src/sweep_deskew.cpp
  src/so3_jacobians.cpp
  src/robust_kernel.cpp
  src/voxel_downsample.cpp
)
target_include_directories(mapstation_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_geometry PUBLIC Eigen3::Eigen)
target_compile_options(mapstation_geometry PRIVATE ${MAPSTATION_WARNINGS})
