# hw_tests: the built-in body, the virtual scanner and its exports, the devices, the frame a scan
# file is read in; the MakeHuman and SMPL tests read ../shared/data and skip when it is absent.
soma_test(hw_tests
  SOURCES test_body.cpp test_body_landmarks.cpp test_scanner.cpp test_shared_subjects.cpp test_makehuman_pose.cpp
          test_scan_export.cpp test_file_frame.cpp
  LINK soma_hw soma_io)
