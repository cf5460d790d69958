hjtab_add_test(test_formats SOURCES hjt_roundtrip_test.cpp atomic_file_test.cpp npy_test.cpp convert_test.cpp
  archive_test.cpp interop_test.cpp output_path_test.cpp text_checks_test.cpp full_disk_test.cpp
  convert_validation_test.cpp fuzz_findings_test.cpp foreign_grid_test.cpp metadata_zstd_test.cpp LIBS hjtab::formats)
