# install(): headers, libraries, the hjtab tool, find_package(hjtab CONFIG) and hjtab-runtime.pc.
include(CMakePackageConfigHelpers)
set(HJTAB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hjtab)

install(TARGETS hjtab_tables hjtab_runtime hjtab_runtime_shared hjtab_formats
  EXPORT hjtabTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS hjtab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(module tables runtime formats)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/generated/hjtab/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hjtab)

install(EXPORT hjtabTargets NAMESPACE hjtab:: DESTINATION ${HJTAB_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hjtabConfig.cmake.in
  ${PROJECT_BINARY_DIR}/hjtabConfig.cmake INSTALL_DESTINATION ${HJTAB_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hjtabConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hjtabConfig.cmake ${PROJECT_BINARY_DIR}/hjtabConfigVersion.cmake
  DESTINATION ${HJTAB_CMAKE_DIR})

configure_file(${PROJECT_SOURCE_DIR}/cmake/hjtab-runtime.pc.in ${PROJECT_BINARY_DIR}/hjtab-runtime.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/hjtab-runtime.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
