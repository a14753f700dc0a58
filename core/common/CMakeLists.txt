# core/common: the bottom of core, below geometry: how long-running work reports progress and
# iterations and learns it should stop (progress.hpp), and the vocabulary every result shares
# (run_summary.hpp). Header-only, std only, so every capability library can use it.
add_library(mapstation_common INTERFACE)
target_include_directories(mapstation_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
