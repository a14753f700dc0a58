# The command line as a user runs it: the top level, `mapstation info` on every format, the
# demo's main job end to end on a short simulated session, and an imported (drifted) odometry
# through loops, posegraph and refine.
mapstation_add_test(app_cli_tests SOURCES info_cli_test.cpp demo_pipeline_test.cpp imported_odometry_test.cpp LIBS mapstation_session mapstation_io nlohmann_json::nlohmann_json TIMEOUT 1200)
add_dependencies(app_cli_tests mapstation)
# The subcommands' flag parser (app/flags.hpp) on its own.
mapstation_add_test(app_flags_tests SOURCES flags_test.cpp LIBS mapstation_app_cli)
# The loop-closure claim of scripts/bench loops on a 100 s drive (about a minute): accepted loops
# within 0.2 m / 1 deg of the truth, the ATE of a drifted odometry cut by more than 3x.
mapstation_add_test(loop_closure_claim_tests SOURCES loop_closure_claim_test.cpp
  LIBS mapstation_session mapstation_io nlohmann_json::nlohmann_json TIMEOUT 1200)
add_dependencies(loop_closure_claim_tests mapstation)
# `mapstation convert` as a user runs it: the summary line, the flags, bad input.
mapstation_add_test(convert_cli_tests SOURCES convert_cli_test.cpp LIBS mapstation_io)
add_dependencies(convert_cli_tests mapstation)
# `mapstation PATH` (#18): not a session (exit 1), a session or nothing opens the GUI, the backup
# of a corrupt session.json named, `info` on a stale plan.
mapstation_add_test(app_session_argument_tests SOURCES session_argument_cli_test.cpp
  LIBS mapstation_session mapstation_mapping mapstation_io)
add_dependencies(app_session_argument_tests mapstation)
# main()'s process memory policy (app/process_memory.hpp), in an executable of its own: it changes
# how the whole process allocates.
mapstation_add_test(app_process_memory_tests SOURCES process_memory_test.cpp LIBS mapstation_app_cli)
