# Reliability (issue 10): crash-safe saves, failing saves, resource limits on input, determinism
# across thread counts, and the replay of every fuzz crash reproducer. The fuzz targets themselves
# (libFuzzer, clang) are in fuzz/ and built only by scripts/fuzz (MAPSTATION_FUZZ=ON).

# Every file under tests/data/fuzz/<target>/ fed to the parser of <target>: IoError, not a crash.
mapstation_add_test(reliability_fuzz_regression_tests
  SOURCES fuzz_regression_test.cpp fuzz/fuzz_targets.cpp
  LIBS mapstation_io mapstation_session mapstation_recording)
target_include_directories(reliability_fuzz_regression_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz
  ${PROJECT_SOURCE_DIR}/core/recording/src)

# SIGKILL during saves, RLIMIT_FSIZE and read-only folders, oversized size fields and nesting.
mapstation_add_test(reliability_tests
  SOURCES crash_safe_save_test.cpp save_failure_test.cpp input_limits_test.cpp reliability_fixtures.cpp
  LIBS mapstation_session mapstation_io)

# Same session and parameters on 1 and 2 threads: same odometry (a simulated garage drive).
mapstation_add_test(reliability_determinism_tests
  SOURCES determinism_test.cpp
  LIBS mapstation_pipeline mapstation_odometry mapstation_simulation mapstation_session)
target_include_directories(reliability_determinism_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/pipeline/src)

if(MAPSTATION_BUILD_BENCHMARKS)
  # Peak RSS of a child process (e.g. `mapstation --batch`), for the memory figure in the README.
  add_executable(reliability_peak_rss peak_rss.cpp)
  target_compile_options(reliability_peak_rss PRIVATE ${MAPSTATION_WARNINGS})
endif()

# OSMesa under LeakSanitizer without a suppression for it (gui/src/osmesa_context.cpp): clean when
# every context is destroyed, a report when one is not. Runs in the sanitizer build, skips elsewhere.
if(TARGET mapstation_gui)
  add_executable(reliability_osmesa_leak_probe osmesa_leak_probe.cpp)
  target_link_libraries(reliability_osmesa_leak_probe PRIVATE mapstation_gui)
  target_compile_options(reliability_osmesa_leak_probe PRIVATE ${MAPSTATION_WARNINGS})
  add_test(NAME reliability_osmesa_leak
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/osmesa_leak_test.sh $<TARGET_FILE:reliability_osmesa_leak_probe>
            "--sanitizers=${_mapstation_sanitizers}")
  set_tests_properties(reliability_osmesa_leak PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120
    LABELS gui_osmesa_leak)
endif()
