# hjtab::tables — the data model (Axis, Grid, Table, TableSet, Error); standard library only.
add_library(hjtab_tables src/axis.cpp src/grid.cpp src/table.cpp)
target_include_directories(hjtab_tables PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(hjtab_tables PROPERTIES EXPORT_NAME tables)
hjtab_warnings(hjtab_tables)
add_library(hjtab::tables ALIAS hjtab_tables)
