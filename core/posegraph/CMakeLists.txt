# core/posegraph: pose-graph SLAM back end: SE(3)/SE(2) graphs apart from their Values,
# Levenberg-Marquardt over block-sparse normal equations (CHOLMOD or Eigen, symbolic
# factorization reused), three rotation parameterizations, robust kernels, odometry and chordal
# initialization, g2o chi2 and SE-Sync objective evaluators. TBB only inside the .cpp files.
find_package(TBB REQUIRED)
find_path(MAPSTATION_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(MAPSTATION_CHOLMOD_LIBRARY cholmod REQUIRED)

add_library(mapstation_posegraph STATIC
  src/graph.cpp
  src/options.cpp
  src/summary.cpp
  src/parameterization.cpp
  src/residuals.cpp
  src/information.cpp
  src/cost.cpp
  src/initialization.cpp
  src/g2o_graph.cpp
  src/block_normal_equations.cpp
  src/levenberg_marquardt.cpp
  src/graph_problem.cpp
  src/optimizer.cpp
  src/summary_json.cpp
)
target_include_directories(mapstation_posegraph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${MAPSTATION_CHOLMOD_INCLUDE_DIR})
target_link_libraries(mapstation_posegraph PUBLIC mapstation_geometry mapstation_io Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb ${MAPSTATION_CHOLMOD_LIBRARY})
target_compile_options(mapstation_posegraph PRIVATE ${MAPSTATION_WARNINGS})
# Progress / iterations / cancel and the shared result vocabulary (core/common).
target_link_libraries(mapstation_posegraph PUBLIC mapstation_common)
