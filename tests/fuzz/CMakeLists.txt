# libFuzzer targets for the readers of untrusted bytes (.hjt, .npy, Boost archives, HDF5, MATLAB,
# build specs and scenarios). They need
# clang (-fsanitize=fuzzer): as part of the main (g++) build this file registers ctest tests that
# configure and build this same folder as a separate clang project, then run each target for a
# bounded time over the seed corpus in corpus/. Run alone, it is that clang project.
cmake_minimum_required(VERSION 3.20)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(hjtab_fuzz LANGUAGES C CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "the fuzz targets need clang++ (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  get_filename_component(root ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
  find_package(nlohmann_json 3 CONFIG REQUIRED)
  find_library(BOOST_SERIALIZATION boost_serialization REQUIRED)
  set(san -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
  file(GLOB tables_src ${root}/tables/src/*.cpp)
  # The runtime as runtime/CMakeLists.txt builds it: its decoders (src/codec/) with hjtab::coding
  # (shared headers and the no-FMA rule the encoder's bit-exactness needs), the rest as usual.
  include(${root}/runtime/shared/HjtabCoding.cmake)
  file(GLOB_RECURSE runtime_src ${root}/runtime/src/*.cpp)
  file(GLOB_RECURSE runtime_codec_src ${root}/runtime/src/codec/*.cpp)
  list(REMOVE_ITEM runtime_src ${runtime_codec_src})
  add_library(fuzz_runtime_codec OBJECT ${runtime_codec_src})
  target_include_directories(fuzz_runtime_codec PRIVATE ${root}/runtime/include ${root}/runtime/src)
  target_compile_options(fuzz_runtime_codec PRIVATE ${san} -fsanitize=fuzzer-no-link)
  target_link_libraries(fuzz_runtime_codec PRIVATE hjtab_coding)
  add_library(fuzz_code STATIC ${tables_src} ${runtime_src} $<TARGET_OBJECTS:fuzz_runtime_codec> ${root}/formats/src/npy.cpp
    ${root}/formats/src/archive.cpp ${root}/formats/src/set_description.cpp ${root}/formats/src/atomic_file.cpp
    ${root}/formats/src/text_checks.cpp ${root}/formats/src/memory_budget.cpp ${root}/formats/src/foreign_grid.cpp)
  target_include_directories(fuzz_code PUBLIC ${root}/tables/include ${root}/runtime/include ${root}/formats/include
    PRIVATE ${root}/runtime/src ${root}/runtime/shared/include)
  target_compile_options(fuzz_code PUBLIC ${san} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(fuzz_code PUBLIC -fsanitize=address,undefined)
  target_link_libraries(fuzz_code PUBLIC nlohmann_json::nlohmann_json ${BOOST_SERIALIZATION})
  # The HDF5 and MATLAB readers, with the system libraries (not instrumented; ASan still sees
  # their heap through its malloc).
  find_path(HDF5_INCLUDE hdf5.h PATH_SUFFIXES hdf5/serial REQUIRED)
  find_library(HDF5_LIB NAMES hdf5_serial hdf5 REQUIRED)
  find_library(MATIO_LIB matio REQUIRED)
  add_library(fuzz_matrix_files STATIC ${root}/formats/src/hdf5_io.cpp ${root}/formats/src/mat_read.cpp
    ${root}/formats/src/mat_write.cpp)
  target_include_directories(fuzz_matrix_files SYSTEM PRIVATE ${HDF5_INCLUDE})
  target_compile_options(fuzz_matrix_files PRIVATE -fsanitize=fuzzer-no-link)
  target_link_libraries(fuzz_matrix_files PUBLIC fuzz_code ${HDF5_LIB} ${MATIO_LIB})
  # The spec readers: hjb without the report and the clouds (plan_build validates with every
  # solver, so their translation units link in), and the scenario reader. Compiled without
  # -fopenmp (one thread); the OpenMP runtime only for the omp_get_* calls.
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  find_package(Eigen3 3.4 CONFIG REQUIRED)
  find_package(tomlplusplus CONFIG REQUIRED)
  find_path(SUITESPARSE_INCLUDE umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
  find_library(UMFPACK_LIB umfpack REQUIRED)
  file(GLOB_RECURSE hjb_src ${root}/hjb/src/*.cpp)
  list(FILTER hjb_src EXCLUDE REGEX "/(report/[^/]*|cloud)\\.cpp$")
  # Custom models are read (parser, analysis) but neither compiled nor solved: their solver
  # instantiations would double this build, and a compiler run per input would stall the fuzzer.
  list(FILTER hjb_src EXCLUDE REGEX "/(custom/sl_shapes_d[0-9]|levelset/custom_solve_[0-9])\\.cpp$")
  add_library(fuzz_specs STATIC ${hjb_src} ${root}/sim/src/scenario.cpp)
  target_compile_definitions(fuzz_specs PRIVATE HJTAB_NO_CUSTOM_SOLVERS=1)
  find_path(XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
  find_library(XXHASH_LIBRARY xxhash REQUIRED)
  target_include_directories(fuzz_specs PUBLIC ${root}/hjb/include ${root}/sim/include
    PRIVATE ${SUITESPARSE_INCLUDE} ${XXHASH_INCLUDE_DIR})
  target_compile_options(fuzz_specs PRIVATE -fsanitize=fuzzer-no-link -Wno-unknown-pragmas)
  target_link_libraries(fuzz_specs PUBLIC fuzz_code Eigen3::Eigen tomlplusplus::tomlplusplus
    ${UMFPACK_LIB} ${OpenMP_CXX_LIBRARIES} ${XXHASH_LIBRARY} ${CMAKE_DL_LIBS})
  foreach(t hjt npy archive payload h5 mat spec scenario)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${t} PRIVATE fuzz_code)
  endforeach()
  target_link_libraries(fuzz_h5 PRIVATE fuzz_matrix_files)
  target_link_libraries(fuzz_mat PRIVATE fuzz_matrix_files)
  target_link_libraries(fuzz_spec PRIVATE fuzz_specs)
  target_link_libraries(fuzz_scenario PRIVATE fuzz_specs)
  return()
endif()

find_program(HJTAB_CLANGXX NAMES clang++ clang++-14)
find_program(HJTAB_CLANG NAMES clang clang-14)
option(HJTAB_FUZZ_TESTS "Build and run the libFuzzer targets as ctest tests (needs clang)" ON)
set(HJTAB_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs in the test suite")
if(NOT HJTAB_FUZZ_TESTS OR NOT HJTAB_CLANGXX OR NOT HJTAB_CLANG OR HJTAB_SANITIZE)
  # The fuzz targets carry their own ASan+UBSan; the sanitizer build of the suite skips them.
  return()
endif()
set(fuzz_build ${CMAKE_BINARY_DIR}/fuzz)
add_test(NAME fuzz_build COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh build ${fuzz_build}
  ${CMAKE_CURRENT_SOURCE_DIR} ${HJTAB_CLANG} ${HJTAB_CLANGXX})
set_tests_properties(fuzz_build PROPERTIES FIXTURES_SETUP fuzz LABELS "fuzz;no-sanitize" TIMEOUT 900)
foreach(t hjt npy archive payload h5 mat spec scenario)
  add_test(NAME fuzz_${t} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh run ${fuzz_build}
    ${CMAKE_CURRENT_SOURCE_DIR} ${t} ${HJTAB_FUZZ_SECONDS})
  set_tests_properties(fuzz_${t} PROPERTIES FIXTURES_REQUIRED fuzz LABELS "fuzz;no-sanitize"
    TIMEOUT 300 RUN_SERIAL ON)
endforeach()
