# End-to-end tests of the hjtab binary: every *_test.cpp in this folder.
file(GLOB HJTAB_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
hjtab_add_test(test_cli SOURCES ${HJTAB_CLI_TESTS} LIBS hjtab::formats nlohmann_json::nlohmann_json)
add_dependencies(test_cli hjtab)
foreach(module hjb compress)  # the report test recomputes the numbers of report.json
  if(TARGET hjtab_${module})
    target_link_libraries(test_cli PRIVATE hjtab::${module})
  endif()
endforeach()
# The headless-Chromium check of report.html is kept out of discovery (tagged [.][slow]) and
# registered here, labelled no-sanitize: the browser is not instrumented and only slows ASan runs.
add_test(NAME report_html_in_chromium COMMAND test_cli "[browser]")
set_tests_properties(report_html_in_chromium PROPERTIES LABELS no-sanitize TIMEOUT 600)
# exit_codes_test.cpp also checks the CLI's mapping of exceptions itself (cli/src/exit_codes.cpp).
target_sources(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/cli/src/exit_codes.cpp)
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/cli/src)
