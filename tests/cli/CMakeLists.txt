hjtab_add_test(test_cli SOURCES cli_test.cpp convert_test.cpp LIBS hjtab::formats nlohmann_json::nlohmann_json)
add_dependencies(test_cli hjtab)
