# io tests write their own small TUM folders, images, videos and YAML files into the scratch
# directory; one test reads the real fr1/xyz clip from DROPD_DATA.
dropd_add_test_suite(dropd_io_tests
  SOURCES
    association_test.cc
    atomic_file_writer_test.cc
    calibration_yaml_test.cc
    depth_image_test.cc
    image_folder_reader_test.cc
    kitti_trajectory_io_test.cc
    orbslam_settings_test.cc
    sequence_factory_test.cc
    text_fields_test.cc
    timestamped_list_test.cc
    tum_rgbd_reader_test.cc
    tum_trajectory_io_test.cc
    video_reader_test.cc
  LIBS
    dropd::io)
