# core/registration: pairwise registration (ICP point-to-point, point-to-plane ICP, NDT), its
# preprocessing (voxel downsampling, range filter, k-NN normals and covariances) and the
# loop-closure candidate proposal, and Scan Context place recognition for revisits beyond its
# radius. Plain Eigen/std types in the API; nanoflann and TBB only inside.
find_package(TBB REQUIRED)

add_library(mapstation_registration STATIC
  src/parallel.cpp
  src/preprocessing.cpp
  src/kdtree.cpp
  src/local_geometry.cpp
  src/robust_kernel.cpp
  src/residuals.cpp
  src/solver_support.cpp
  src/registration_result.cpp
  src/icp.cpp
  src/ndt.cpp
  src/register_clouds.cpp
  src/loop_candidates.cpp
  src/loop_consistency.cpp
  src/loop_ranking.cpp
  src/loop_submap.cpp
  src/scan_context.cpp
  src/place_recognition.cpp
  src/bev_overlap.cpp
  src/transform_file.cpp
)
target_include_directories(mapstation_registration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_registration PUBLIC mapstation_geometry PRIVATE mapstation_io TBB::tbb)
target_compile_options(mapstation_registration PRIVATE ${MAPSTATION_WARNINGS})
# Progress / iterations / cancel and the shared result vocabulary (core/common).
target_link_libraries(mapstation_registration PUBLIC mapstation_common)
