# The command line as a user runs it: the top level and `mapstation info` on every format.
mapstation_add_test(app_cli_tests SOURCES info_cli_test.cpp LIBS mapstation_session mapstation_io)
add_dependencies(app_cli_tests mapstation)
