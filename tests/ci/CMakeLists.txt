# Tests of the CI glue itself: the test-floor check (check_test_floors.py, run by scripts/test
# before ctest), scripts/common.sh's reconfigure of a stale build folder, and the removal of test
# folders, and the README's copies of the bench tables. One suite for the floor check: the label ci_script_tests.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_test(NAME ci_check_test_floors
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_test_floors_test.py)
add_test(NAME ci_common_sh_reconfigure
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/common_sh_reconfigure_test.sh ${PROJECT_SOURCE_DIR})

add_executable(ci_temp_dir_cleanup_probe temp_dir_cleanup_probe.cpp)
target_link_libraries(ci_temp_dir_cleanup_probe PRIVATE mapstation_test_support GTest::gtest_main)
target_compile_options(ci_temp_dir_cleanup_probe PRIVATE ${MAPSTATION_WARNINGS})
add_test(NAME ci_temp_dir_cleanup
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/temp_dir_cleanup_test.sh $<TARGET_FILE:ci_temp_dir_cleanup_probe>)

# The list of tests the sanitizer stage leaves to the nightly run (tests/ci/sanitizer_nightly.txt).
add_test(NAME ci_sanitizer_nightly
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/sanitizer_nightly_test.py)

# The README's measured tables are copies of bench-results/*.md (scripts/bench_tools/readme_figures.py):
# a README edited by hand, or a bench file changed without copying it in, fails here.
add_test(NAME ci_readme_figures
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/bench_tools/readme_figures.py --check
    ${PROJECT_SOURCE_DIR}/README.md)

set_tests_properties(ci_check_test_floors ci_common_sh_reconfigure ci_temp_dir_cleanup ci_readme_figures
  ci_sanitizer_nightly
  PROPERTIES LABELS ci_script_tests TIMEOUT 120)
