add_library(mapstation_session STATIC
  src/session.cpp
)
target_include_directories(mapstation_session PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mapstation_session PUBLIC mapstation_io nlohmann_json::nlohmann_json)
target_compile_options(mapstation_session PRIVATE ${MAPSTATION_WARNINGS})
