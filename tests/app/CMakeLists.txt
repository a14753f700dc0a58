# The command line as a user runs it: the top level, `mapstation info` on every format, the
# demo's main job end to end on a short simulated session, and an imported (drifted) odometry
# through loops, posegraph and refine.
mapstation_add_test(app_cli_tests SOURCES info_cli_test.cpp demo_pipeline_test.cpp imported_odometry_test.cpp LIBS mapstation_session mapstation_io nlohmann_json::nlohmann_json)
add_dependencies(app_cli_tests mapstation)
# The subcommands' flag parser (app/flags.hpp) on its own.
mapstation_add_test(app_flags_tests SOURCES flags_test.cpp LIBS mapstation_app_cli)
