# core/mapping: 3D map -> 2D occupancy grid (flatten), the no-go mask layer and the grid edit
# operations with undo. OpenCV is used only inside the .cpp files (PNG codec, morphology).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
find_package(TBB REQUIRED)

add_library(mapstation_mapping STATIC
  src/nogo_mask.cpp
  # flatten
  src/flatten_options.cpp
  src/voxel_store.cpp
  src/floor_growth.cpp
  src/flatten.cpp
  # grid edits and their undo
  src/grid_diff.cpp
  src/grid_edits.cpp
  src/grid_cleanup.cpp
  src/grid_editor.cpp
  src/grid_render.cpp
)
target_include_directories(mapstation_mapping PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_mapping PUBLIC mapstation_geometry mapstation_io)
target_compile_options(mapstation_mapping PRIVATE ${MAPSTATION_WARNINGS})
target_link_libraries(mapstation_mapping PRIVATE opencv_core opencv_imgcodecs opencv_imgproc TBB::tbb)

# Grid edits as session Commands (one undo history with the rest of the session), apart so the
# mapping library itself stays free of the session model.
add_library(mapstation_mapping_commands STATIC src/grid_command.cpp)
target_include_directories(mapstation_mapping_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_mapping_commands PUBLIC mapstation_mapping mapstation_session)
target_compile_options(mapstation_mapping_commands PRIVATE ${MAPSTATION_WARNINGS})
