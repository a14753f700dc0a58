# core/session: the model (Session with its grid and plan, its JSON form and crash-safe store,
# the SessionDocument with save, autosave and recovery), the Commands that change it, HDMapping
# session import, and the assembly of a new session from scan files or a recording.
add_library(mapstation_session STATIC
  src/session.cpp
  src/json_fields.cpp
  src/session_json.cpp
  src/session_store.cpp
  src/session_parts.cpp
  src/grid_commands.cpp
  src/point_deletions.cpp
  src/point_deletions_json.cpp
  src/session_document.cpp
  src/autosave.cpp
  src/command.cpp
  src/command_stack.cpp
  src/hdmapping.cpp
  src/scan_files.cpp
  src/initial_poses.cpp
  src/new_session.cpp
  src/odometry_edges.cpp
  src/bag_session.cpp
  # Plan staleness (#18): the plan checked against the grid as it is now.
  src/plan_staleness.cpp
  src/plan_csv.cpp
  src/session_backup.cpp
)
target_include_directories(mapstation_session PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# mapping for the grid's types and edits (GridLayers, GridDiff): the session owns the grid.
target_link_libraries(mapstation_session PUBLIC mapstation_io mapstation_mapping nlohmann_json::nlohmann_json)
# Only bag_session.cpp reads recordings; no public session header includes recording headers.
target_link_libraries(mapstation_session PRIVATE mapstation_recording)
target_compile_options(mapstation_session PRIVATE ${MAPSTATION_WARNINGS})
# Progress reports (core/common).
target_link_libraries(mapstation_session PUBLIC mapstation_common)
# Plan staleness (#18): the collision recheck is planning's (checkPath); no public session header includes it.
target_link_libraries(mapstation_session PRIVATE mapstation_planning)
