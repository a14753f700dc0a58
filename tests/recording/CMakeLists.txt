# core/recording: the message decoders on hand-made ROS 1 / CDR bytes, and the ROS 1 bag reader
# on bags written by the rosbag Python package Debian ships (write_ros1_bags.py).
mapstation_add_test(recording_ros1_tests
  SOURCES message_decoder_test.cpp
  LIBS mapstation_recording)
