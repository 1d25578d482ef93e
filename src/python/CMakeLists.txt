# The `pneumarm` Python package: the extension module pneumarm._pneumarm (pybind11) over
# the library, and the pure-Python part in pneumarm/. Both are put together in
# <build>/python/pneumarm/, so that PYTHONPATH=<build>/python imports the build tree,
# and installed into the interpreter's site-packages (PNEUMARM_PYTHON_INSTALL_DIR,
# relative to the install prefix).
set(PNEUMARM_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/pneumarm)

file(GLOB binding_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(pneumarm_python MODULE NO_EXTRAS ${binding_sources})
set_target_properties(pneumarm_python PROPERTIES
  OUTPUT_NAME _pneumarm
  LIBRARY_OUTPUT_DIRECTORY ${PNEUMARM_PYTHON_PACKAGE_DIR})
target_compile_options(pneumarm_python PRIVATE ${PNEUMARM_WARNINGS})
# the library's symbols stay inside the module (another copy may be loaded beside it)
target_link_options(pneumarm_python PRIVATE -Wl,--exclude-libs,ALL)
target_link_libraries(pneumarm_python PRIVATE pneumarm)

# the pure-Python part, copied beside the module at build time
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pneumarm/*.py)
set(package_copies)
foreach(source ${package_sources})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${PNEUMARM_PYTHON_PACKAGE_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${PNEUMARM_PYTHON_PACKAGE_DIR}/${name}
    DEPENDS ${source})
  list(APPEND package_copies ${PNEUMARM_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(pneumarm_python_package ALL DEPENDS ${package_copies})
add_dependencies(pneumarm_python pneumarm_python_package)

# site-packages of the interpreter under the install prefix: where it looks for a
# prefix of its own (Debian: /usr/local/lib/python3.X/dist-packages), else the
# standard lib/python3.X/site-packages
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import os, sys, sysconfig; p = sysconfig.get_path('platlib'); prefix = sys.argv[1]; print(os.path.relpath(p, prefix) if p.startswith(prefix + os.sep) else sysconfig.get_path('platlib', 'posix_prefix', vars={'base': '', 'platbase': ''}).lstrip(os.sep))"
    ${CMAKE_INSTALL_PREFIX}
  OUTPUT_VARIABLE pneumarm_python_site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(PNEUMARM_PYTHON_INSTALL_DIR ${pneumarm_python_site} CACHE STRING
    "Where the pneumarm Python package is installed, relative to the install prefix")
install(TARGETS pneumarm_python LIBRARY DESTINATION ${PNEUMARM_PYTHON_INSTALL_DIR}/pneumarm)
install(FILES ${package_sources} DESTINATION ${PNEUMARM_PYTHON_INSTALL_DIR}/pneumarm)
