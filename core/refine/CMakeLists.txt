# core/refine: multiview NDT refinement of all scan poses at once (point-to-bucket terms weighted
# by each bucket's inverse covariance, relative-pose priors, sparse LM), and the map-sharpness
# figures that judge it (mean map entropy, plane thickness). Plain Eigen/std types in the API;
# TBB only inside the .cpp files.
find_package(TBB REQUIRED)

add_library(mapstation_refine STATIC
  src/refine_options.cpp
  src/relative_pose_residual.cpp
  src/bucket_grid.cpp
  src/multiview_ndt.cpp
  src/map_quality.cpp
)
target_include_directories(mapstation_refine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_refine PUBLIC mapstation_geometry Eigen3::Eigen PRIVATE TBB::tbb)
target_compile_options(mapstation_refine PRIVATE ${MAPSTATION_WARNINGS})
# Progress / iterations / cancel and the shared result vocabulary (core/common).
target_link_libraries(mapstation_refine PUBLIC mapstation_common)
