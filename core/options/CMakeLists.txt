# core/options: the field tables of the Options structs (option_table.hpp), header-only at the
# bottom of core so pipeline, app and gui share one mechanism for JSON, validation, CLI, GUI and help.
add_library(mapstation_options INTERFACE)
target_include_directories(mapstation_options INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_options INTERFACE nlohmann_json::nlohmann_json)
