mapstation_add_test(geometry_tests SOURCES rotation_test.cpp se3_test.cpp se2_test.cpp point_cloud_test.cpp sweep_deskew_test.cpp LIBS mapstation_geometry)
