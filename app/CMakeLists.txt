# app/ only parses the command line and turns flags into Options; the work is in core/ (and gui/).
# Each subcommand is one cmd_*.cpp that registers itself (see command.hpp).
file(GLOB MAPSTATION_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
# The command registry and the flag parser, a library of their own so tests/app can test them.
add_library(mapstation_app_cli STATIC command.cpp flags.cpp process_memory.cpp)
target_include_directories(mapstation_app_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mapstation_app_cli PUBLIC mapstation_options)
target_compile_options(mapstation_app_cli PRIVATE ${MAPSTATION_WARNINGS})
add_executable(mapstation main.cpp ${MAPSTATION_COMMAND_SOURCES})
target_link_libraries(mapstation PRIVATE mapstation_app_cli)
target_link_libraries(mapstation PRIVATE mapstation_pipeline mapstation_simulation mapstation_evaluation mapstation_session
  mapstation_recording mapstation_io mapstation_geometry mapstation_odometry mapstation_registration mapstation_posegraph
  mapstation_refine mapstation_mapping mapstation_planning)
target_compile_definitions(mapstation PRIVATE MAPSTATION_VERSION="${PROJECT_VERSION}")
target_compile_options(mapstation PRIVATE ${MAPSTATION_WARNINGS})
# The GUI and --screenshot (gui/ is skipped with a warning when its packages are missing).
if(TARGET mapstation_gui)
  target_link_libraries(mapstation PRIVATE mapstation_gui)
  target_compile_definitions(mapstation PRIVATE MAPSTATION_HAVE_GUI=1)
endif()
