# core/mapping: 3D map -> 2D occupancy grid (flatten) and the grid edit operations (each returns
# the diff it makes; the session's Commands apply and undo them). OpenCV is used only inside the .cpp files
# (morphology).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
find_package(TBB REQUIRED)

add_library(mapstation_mapping STATIC
  # flatten
  src/flatten_options.cpp
  src/voxel_store.cpp
  src/floor_growth.cpp
  src/flatten.cpp
  # grid edits (their undo is the session's: core/session grid_commands)
  src/grid_diff.cpp
  src/grid_edits.cpp
  src/grid_cleanup.cpp
  src/grid_render.cpp
)
target_include_directories(mapstation_mapping PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_mapping PUBLIC mapstation_geometry mapstation_io)
target_compile_options(mapstation_mapping PRIVATE ${MAPSTATION_WARNINGS})
target_link_libraries(mapstation_mapping PRIVATE opencv_core opencv_imgcodecs opencv_imgproc TBB::tbb)
