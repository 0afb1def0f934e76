# The Python module `gnnav` (pybind11, Debian's pybind11-dev): the runtime for Python robot
# stacks. Installed with the rest: cmake --install --prefix P puts it in P/${GNNAV_PYTHON_DIR},
# the interpreter's own platlib layout under the prefix (sysconfig's posix_prefix scheme:
# lib/python3.X/site-packages; dist-packages for a Debian interpreter, whose site.py looks there).
include(GNUInstallDirs)
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT pybind11_FOUND OR NOT Python3_FOUND)
  message(STATUS "gnnav: Python bindings off (pybind11 or the Python headers not found)")
  return()
endif()
# NO_EXTRAS: no LTO (its serial-compilation warning is noise) and no strip (the build strips on install).
pybind11_add_module(gnnav_python NO_EXTRAS gnnav_python.cpp)
set_target_properties(gnnav_python PROPERTIES OUTPUT_NAME gnnav)
# gnnav::serve for the prior query (serve/prior_query.h), so gnnav.prior answers as serve and `gnnav prior` do.
target_link_libraries(gnnav_python PRIVATE gnnav::runtime_core gnnav::runtime_labels gnnav::runtime_maps gnnav::runtime_search
  gnnav::serve)
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import os, sysconfig; p = sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '/P', 'base': '/P'}); d = 'dist-packages' if 'dist-packages' in sysconfig.get_path('platlib') else 'site-packages'; print(os.path.join(os.path.dirname(os.path.relpath(p, '/P')), d))"
  OUTPUT_VARIABLE _gnnav_python_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _gnnav_python_rc)
if(NOT _gnnav_python_rc EQUAL 0 OR _gnnav_python_dir STREQUAL "")
  set(_gnnav_python_dir "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
endif()
set(GNNAV_PYTHON_DIR "${_gnnav_python_dir}" CACHE STRING "Where to install the Python module, relative to the install prefix")
set(GNNAV_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" CACHE INTERNAL "The interpreter the module is built for (the consumer test runs it)")
install(TARGETS gnnav_python LIBRARY DESTINATION ${GNNAV_PYTHON_DIR})
