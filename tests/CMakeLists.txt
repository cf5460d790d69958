# Catch2 v2 tests, one executable per module; [slow] cases only with -DHJTAB_SLOW_TESTS=ON.
find_package(Catch2 2 CONFIG REQUIRED)
include(Catch)

# The Catch2 main is compiled once and shared: the header is heavy on 2 cores.
add_library(hjtab_catch_main STATIC catch_main.cpp)
target_link_libraries(hjtab_catch_main PUBLIC Catch2::Catch2)

# hjtab_add_test(name SOURCES ... LIBS ...): a test executable whose cases are registered with ctest.
function(hjtab_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE hjtab_catch_main ${T_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${CMAKE_BINARY_DIR}/generated)
  target_compile_definitions(${name} PRIVATE HJTAB_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    HJTAB_CLI_PATH="$<TARGET_FILE:hjtab>" HJTAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(HJTAB_SLOW_TESTS)
    catch_discover_tests(${name} PROPERTIES TIMEOUT 900)
  else()
    catch_discover_tests(${name} TEST_SPEC "~[slow]" PROPERTIES TIMEOUT 600)
  endif()
endfunction()

foreach(module tables runtime hjb compress formats pipeline sim cli distributed fuzz install python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
