# One GoogleTest executable per capability folder; each folder lists its own sources.
include(GoogleTest)

# Test support: locating ../shared/data and the crafted files under tests/data.
add_library(mapstation_test_support STATIC support/test_data.cpp support/temp_dir_cleanup.cpp
  support/run_mapstation.cpp)
target_include_directories(mapstation_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(mapstation_test_support PUBLIC GTest::gtest)
target_compile_definitions(mapstation_test_support PRIVATE
  MAPSTATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MAPSTATION_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  MAPSTATION_BINARY="$<TARGET_FILE:mapstation>")

# mapstation_add_test(NAME SOURCES a.cpp b.cpp LIBS lib1 lib2 [TIMEOUT seconds])
# TIMEOUT (default 300 s) per test case: the end-to-end runs on real data or long simulated drives
# take 3-5 minutes under the sanitizer stage's ASan build and get more.
function(mapstation_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} mapstation_test_support GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${MAPSTATION_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT})
endfunction()

add_subdirectory(options)
add_subdirectory(geometry)
add_subdirectory(io)
add_subdirectory(recording)
add_subdirectory(session)
add_subdirectory(app)
add_subdirectory(evaluation)
add_subdirectory(simulation)
add_subdirectory(pipeline)
add_subdirectory(odometry)
add_subdirectory(registration)
add_subdirectory(posegraph)
add_subdirectory(refine)
add_subdirectory(mapping)
add_subdirectory(planning)
add_subdirectory(gui)
add_subdirectory(reliability)
add_subdirectory(ci)
