# core/session: model, JSON, store, commands, HDMapping import, new-session assembly.
mapstation_add_test(session_tests
  SOURCES session_model_test.cpp session_json_test.cpp session_store_test.cpp command_test.cpp
          hdmapping_test.cpp new_session_test.cpp new_session_odometry_test.cpp odometry_edges_test.cpp
          autosave_test.cpp
  LIBS mapstation_session)

# `mapstation new` end to end: runs the built binary (kept apart so the core tests do not wait for
# the whole application to build).
mapstation_add_test(session_cli_tests SOURCES cmd_new_test.cpp LIBS mapstation_session)
add_dependencies(session_cli_tests mapstation)
