# hjtab::formats — on-disk formats: the .hjt writer (reading goes through the runtime) and converters.
add_library(hjtab_formats src/atomic_file.cpp src/hjt_writer.cpp src/hjt_reader.cpp)
target_include_directories(hjtab_formats PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(hjtab_formats PUBLIC hjtab::tables hjtab::runtime
  PRIVATE nlohmann_json::nlohmann_json ${XXHASH_LIBRARY})
target_include_directories(hjtab_formats PRIVATE ${XXHASH_INCLUDE_DIR})
set_target_properties(hjtab_formats PROPERTIES EXPORT_NAME formats)
hjtab_warnings(hjtab_formats)
add_library(hjtab::formats ALIAS hjtab_formats)
