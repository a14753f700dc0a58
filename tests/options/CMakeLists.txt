# The option tables (core/options) and every step's table walked against its JSON, help and checks.
mapstation_add_test(option_table_tests SOURCES option_table_test.cpp LIBS mapstation_pipeline)
add_dependencies(option_table_tests mapstation)
