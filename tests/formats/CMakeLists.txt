hjtab_add_test(test_formats SOURCES hjt_roundtrip_test.cpp atomic_file_test.cpp LIBS hjtab::formats)
