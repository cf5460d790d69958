# hjtab::formats — on-disk formats: the .hjt writer (reading goes through the runtime) and converters
# (NPY/NPZ via libzip, HDF5, MATLAB .mat via matio, Boost.Serialization archives).
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Boost 1.74 REQUIRED COMPONENTS serialization)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED matio)
pkg_check_modules(LIBZIP REQUIRED libzip)
# Plain library paths, not imported targets, so the installed static hjtab_formats needs no
# find_dependency in hjtabConfig.cmake.
find_library(HJTAB_BOOST_SERIALIZATION boost_serialization HINTS ${Boost_LIBRARY_DIRS} REQUIRED)
# zstd frames of compressed METADATA sections (docs/format.md), a plain path for the same reason.
find_library(HJTAB_ZSTD_LIBRARY zstd REQUIRED)
find_path(HJTAB_ZSTD_INCLUDE_DIR zstd.h REQUIRED)

add_library(hjtab_formats src/atomic_file.cpp src/hjt_writer.cpp src/hjt_reader.cpp
  src/set_description.cpp src/npy.cpp src/npy_io.cpp src/hdf5_io.cpp src/mat_read.cpp src/mat_write.cpp
  src/archive.cpp
  src/convert.cpp src/text_checks.cpp src/memory_budget.cpp src/foreign_grid.cpp
  src/hjt_slab_writer.cpp src/hjt_part_head.cpp)
target_include_directories(hjtab_formats PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(hjtab_formats PUBLIC hjtab::tables hjtab::runtime
  PRIVATE nlohmann_json::nlohmann_json ${XXHASH_LIBRARY} ${HDF5_C_LIBRARIES} ${HJTAB_BOOST_SERIALIZATION}
  ${MATIO_LINK_LIBRARIES} ${LIBZIP_LINK_LIBRARIES} ${HJTAB_ZSTD_LIBRARY})
target_include_directories(hjtab_formats PRIVATE ${XXHASH_INCLUDE_DIR})
target_include_directories(hjtab_formats SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${Boost_INCLUDE_DIRS}
  ${MATIO_INCLUDE_DIRS} ${LIBZIP_INCLUDE_DIRS} ${HJTAB_ZSTD_INCLUDE_DIR})
target_compile_definitions(hjtab_formats PRIVATE ${HDF5_C_DEFINITIONS})
set_target_properties(hjtab_formats PROPERTIES EXPORT_NAME formats)
hjtab_warnings(hjtab_formats)
add_library(hjtab::formats ALIAS hjtab_formats)
