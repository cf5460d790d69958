hjtab_add_test(test_tables SOURCES grid_test.cpp table_test.cpp LIBS hjtab::tables)
