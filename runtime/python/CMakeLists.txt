# The Python module `gnnav` (pybind11, Debian's pybind11-dev): the runtime for Python robot
# stacks. Installed with the rest: cmake --install puts it in ${GNNAV_PYTHON_INSTALL_DIR}.
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT pybind11_FOUND OR NOT Python3_FOUND)
  message(STATUS "gnnav: Python bindings off (pybind11 or the Python headers not found)")
  return()
endif()
# NO_EXTRAS: no LTO (its serial-compilation warning is noise) and no strip (the build strips on install).
pybind11_add_module(gnnav_python NO_EXTRAS gnnav_python.cpp)
set_target_properties(gnnav_python PROPERTIES OUTPUT_NAME gnnav)
target_link_libraries(gnnav_python PRIVATE gnnav::runtime gnnav::runtime_labels)
set(GNNAV_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING "Where to install the Python module")
install(TARGETS gnnav_python LIBRARY DESTINATION ${GNNAV_PYTHON_INSTALL_DIR})
if(GNNAV_BUILD_TESTS)
  add_test(NAME python.search COMMAND ${Python3_EXECUTABLE} -m unittest -v test_python_search
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set(python_env "PYTHONPATH=$<TARGET_FILE_DIR:gnnav_python>" "GNNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(GNNAV_SANITIZE)
    # An instrumented extension module needs the sanitizer runtime loaded before the
    # (uninstrumented) interpreter starts; the interpreter's own allocations at exit are not ours.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      set(asan_runtime_name libclang_rt.asan-x86_64.so)
    else()
      set(asan_runtime_name libasan.so)
    endif()
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${asan_runtime_name}
                    OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    # libstdc++ too: ASan intercepts __cxa_throw only if the C++ runtime is there when it starts,
    # and the interpreter is a C program (without it, the first C++ exception aborts).
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6
                    OUTPUT_VARIABLE cxx_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND python_env "LD_PRELOAD=${asan_runtime}:${cxx_runtime}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  set_tests_properties(python.search PROPERTIES ENVIRONMENT "${python_env}")
endif()
