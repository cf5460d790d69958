# hjtab::runtime — the onboard library: C API, no dependency beyond libc/libm, no exceptions, no RTTI.
file(GLOB HJTAB_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

function(hjtab_runtime_target name kind)
  add_library(${name} ${kind} ${HJTAB_RUNTIME_SOURCES})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(${name} PRIVATE -fno-exceptions -fno-rtti)
  target_link_libraries(${name} PRIVATE m)
  set_target_properties(${name} PROPERTIES OUTPUT_NAME hjtab_runtime VISIBILITY_INLINES_HIDDEN ON)
  hjtab_warnings(${name})
endfunction()

hjtab_runtime_target(hjtab_runtime STATIC)
hjtab_runtime_target(hjtab_runtime_shared SHARED)
set_target_properties(hjtab_runtime PROPERTIES EXPORT_NAME runtime)
set_target_properties(hjtab_runtime_shared PROPERTIES EXPORT_NAME runtime_shared
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
add_library(hjtab::runtime ALIAS hjtab_runtime)
add_library(hjtab::runtime_shared ALIAS hjtab_runtime_shared)
