# Each capability is a small static library with a short public header set.
# Dependencies point downwards: pipeline -> session -> recording/io -> geometry -> common;
# options (the field tables) sits beside common at the bottom.
add_subdirectory(common)
add_subdirectory(options)
add_subdirectory(geometry)
add_subdirectory(io)
add_subdirectory(recording)
add_subdirectory(session)
add_subdirectory(odometry)
add_subdirectory(evaluation)
add_subdirectory(simulation)
add_subdirectory(registration)
add_subdirectory(posegraph)
add_subdirectory(refine)
add_subdirectory(mapping)
add_subdirectory(planning)
add_subdirectory(pipeline)
