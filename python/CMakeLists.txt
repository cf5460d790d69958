# hjtab Python package: the pybind11 extension _hjtab plus the pure-Python parts, assembled in
# ${CMAKE_BINARY_DIR}/python/hjtab (importable with PYTHONPATH=build/python) and installed into
# the site-packages of the interpreter it was built for (Debian's /usr/bin/python3 by default).
find_package(tomlplusplus CONFIG REQUIRED)  # dict specs are written as TOML for the spec parser
file(GLOB HJTAB_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(hjtab_python MODULE NO_EXTRAS ${HJTAB_PY_SOURCES})  # no LTO: slow links on 2 cores
set(HJTAB_PY_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/hjtab)
set_target_properties(hjtab_python PROPERTIES OUTPUT_NAME _hjtab
  LIBRARY_OUTPUT_DIRECTORY ${HJTAB_PY_PACKAGE_DIR})
target_include_directories(hjtab_python PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(hjtab_python PRIVATE hjtab::formats hjtab::hjb hjtab::pipeline hjtab::compress
  nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
hjtab_warnings(hjtab_python)

# The pure-Python files are copied next to the extension at build time (edits show up on rebuild).
set(HJTAB_PY_FILES __init__.py __init__.pyi plot.py plot.pyi _progress.py py.typed)
set(HJTAB_PY_COPIES)
foreach(f ${HJTAB_PY_FILES})
  add_custom_command(OUTPUT ${HJTAB_PY_PACKAGE_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/hjtab/${f} ${HJTAB_PY_PACKAGE_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hjtab/${f})
  list(APPEND HJTAB_PY_COPIES ${HJTAB_PY_PACKAGE_DIR}/${f})
endforeach()
add_custom_target(hjtab_python_files ALL DEPENDS ${HJTAB_PY_COPIES})
add_dependencies(hjtab_python hjtab_python_files)

# Install relative to CMAKE_INSTALL_PREFIX: for /usr/local (the default) that is where Debian's
# python3 looks (lib/python3.X/dist-packages); override with -DHJTAB_PYTHON_INSTALL_DIR=.
if(NOT DEFINED HJTAB_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${PYTHON_EXECUTABLE} -c
    "import os,sys,sysconfig; s=sysconfig.get_default_scheme() if hasattr(sysconfig,'get_default_scheme') else ''; p=sysconfig.get_path('platlib'); print(os.path.relpath(p, '/usr/local' if s=='posix_local' else sys.prefix))"
    OUTPUT_VARIABLE HJTAB_PY_REL OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE HJTAB_PY_RC)
  if(NOT HJTAB_PY_RC EQUAL 0 OR HJTAB_PY_REL STREQUAL "")
    set(HJTAB_PY_REL lib/python3/dist-packages)
  endif()
  set(HJTAB_PYTHON_INSTALL_DIR ${HJTAB_PY_REL} CACHE STRING "Install folder of the hjtab Python package, relative to the prefix")
endif()
install(TARGETS hjtab_python LIBRARY DESTINATION ${HJTAB_PYTHON_INSTALL_DIR}/hjtab)
foreach(f ${HJTAB_PY_FILES})
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/hjtab/${f} DESTINATION ${HJTAB_PYTHON_INSTALL_DIR}/hjtab)
endforeach()
message(STATUS "hjtab Python module for ${PYTHON_EXECUTABLE}, installed to <prefix>/${HJTAB_PYTHON_INSTALL_DIR}")
