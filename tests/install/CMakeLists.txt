# Installs the build into a temporary prefix and builds a C consumer against it twice:
# with find_package(hjtab CONFIG) and with pkg-config (hjtab-runtime.pc).
add_test(NAME install_and_consume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/consumer $<TARGET_FILE:hjtab> ${PROJECT_SOURCE_DIR}/examples/embedded)
set_tests_properties(install_and_consume PROPERTIES LABELS no-sanitize TIMEOUT 300)
