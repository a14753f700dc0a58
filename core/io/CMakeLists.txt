# core/io: readers and writers for every file format MapStation touches.
# PCL is used only inside src/pcl_clouds.cpp (PCD/PLY); its headers never reach our public ones.
find_package(PCL 1.12 REQUIRED COMPONENTS common io)

add_library(mapstation_io STATIC
  src/error.cpp
  src/text_reader.cpp
  src/atomic_file.cpp
  # point clouds (helper A)
  # text formats (helper B)
)
target_include_directories(mapstation_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_io PUBLIC mapstation_geometry)
target_compile_options(mapstation_io PRIVATE ${MAPSTATION_WARNINGS})
