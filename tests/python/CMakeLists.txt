# pytest suites of the Python bindings, one ctest entry per file, run with the interpreter the
# module was built for. Labelled no-sanitize: an extension cannot load into python3 under ASan.
if(NOT TARGET hjtab_python)
  return()
endif()
execute_process(COMMAND ${PYTHON_EXECUTABLE} -c "import pytest" RESULT_VARIABLE HJTAB_NO_PYTEST
  OUTPUT_QUIET ERROR_QUIET)
if(HJTAB_NO_PYTEST)
  message(STATUS "pytest not found for ${PYTHON_EXECUTABLE}: the Python tests are not registered")
  return()
endif()
file(GLOB HJTAB_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${HJTAB_PY_TESTS})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME python_${name}
    COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  # pytest exits 5 when it collected nothing (conftest.py ignores the files without the module).
  set_tests_properties(python_${name} PROPERTIES LABELS no-sanitize TIMEOUT 300 SKIP_RETURN_CODE 5
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;HJTAB_CLI=$<TARGET_FILE:hjtab>;HJTAB_RUNTIME_LIB=$<TARGET_FILE:hjtab_runtime_shared>;HJTAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
endforeach()

add_test(NAME python_install
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_check.sh ${CMAKE_BINARY_DIR} ${PYTHON_EXECUTABLE}
          ${HJTAB_PYTHON_INSTALL_DIR} $<TARGET_FILE:hjtab>)
set_tests_properties(python_install PROPERTIES LABELS no-sanitize TIMEOUT 300)
