# The Python module `tristereo` (pybind11): the tool's run-time pipelines on numpy arrays.
# It links the tool's support library (examples/tool), so that it runs the very code of the
# `tristereo` command, and builds in a few seconds. Debian: pybind11-dev, python3-dev,
# python3-numpy; `make python` builds it into <build>/python.
# Python_EXECUTABLE picks the interpreter (make python: Debian's /usr/bin/python3).
find_package(Python 3.6 COMPONENTS Interpreter Development.Module QUIET)
if(NOT Python_FOUND)
  message(STATUS "tristereo: Python's headers not found (Debian: python3-dev); the Python module is left out")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "tristereo: pybind11 not found (Debian: pybind11-dev); the Python module is left out")
  return()
endif()
message(STATUS "tristereo: the Python module for ${Python_EXECUTABLE} (${Python_VERSION})")
set_property(GLOBAL PROPERTY TRISTEREO_PYTHON_EXECUTABLE "${Python_EXECUTABLE}")  # tests/ runs pytest with it

# the module is a shared object: the support library it links compiles position-independent
set_target_properties(tristereo_tool_support PROPERTIES POSITION_INDEPENDENT_CODE ON)
# NO_EXTRAS: no link-time optimization (the pipelines are compiled already), no stripping
pybind11_add_module(tristereo_python MODULE NO_EXTRAS tristereo_python.cpp)
set_target_properties(tristereo_python PROPERTIES OUTPUT_NAME tristereo
                      LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/python")
target_link_libraries(tristereo_python PRIVATE tristereo_tool_support)
# only the bindings compile here (the pipelines are the tool's, compiled already): -O1 does for them
target_compile_options(tristereo_python PRIVATE ${TRISTEREO_WARNINGS} "$<$<CONFIG:Release>:-O1>")
target_compile_definitions(tristereo_python PRIVATE TRISTEREO_VERSION="${PROJECT_VERSION}")
if(TRISTEREO_INSTALL)
  # the interpreter's own site-packages folder, under the install prefix
  execute_process(COMMAND "${Python_EXECUTABLE}" -c
                  "import sysconfig; print(sysconfig.get_path('platlib', vars={'platbase': '', 'base': ''}).lstrip('/'))"
                  OUTPUT_VARIABLE tristereo_python_site OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(TRISTEREO_PYTHON_INSTALL_DIR "${tristereo_python_site}" CACHE STRING
      "Where `make install` puts the Python module, under CMAKE_INSTALL_PREFIX")
  install(TARGETS tristereo_python LIBRARY DESTINATION "${TRISTEREO_PYTHON_INSTALL_DIR}")
endif()
