# Included by the top-level CMakeLists.txt: finds the Python the bindings
# are built for, and pybind11. Sets CORNERING_PYTHON (ON when both are
# there) and CORNERING_PYTHON_INSTALL_DIR; says in a message why the module is
# skipped otherwise, so that the C++ build never breaks for want of Python.
#
# The interpreter is Debian's /usr/bin/python3 when it exists: it is the one
# that sees python3-numpy and python3-pytest, whatever other python3 (pyenv,
# a virtual environment) comes first on PATH. -DPython3_EXECUTABLE=... chooses
# another.
set(CORNERING_PYTHON OFF)
if(NOT CORNERING_BUILD_PYTHON)
  return()
endif()
if(CORNERING_SANITIZE OR CORNERING_BUILD_FUZZERS)
  # An instrumented extension needs the sanitizer runtime loaded before the interpreter.
  message(STATUS "cornering: the Python module is not built with the sanitizers or fuzzers")
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the bindings")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(NOT Python3_FOUND)
  message(STATUS "cornering: no Python 3 interpreter with its headers (python3-dev): the Python module is skipped")
  return()
endif()
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "cornering: pybind11 not found (pybind11-dev): the Python module is skipped")
  return()
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy"
  RESULT_VARIABLE numpy_status OUTPUT_QUIET ERROR_QUIET)
if(NOT numpy_status EQUAL 0)
  message(STATUS "cornering: ${Python3_EXECUTABLE} has no numpy (python3-numpy): the Python module is skipped")
  return()
endif()

# Where `cmake --install` puts the package, relative to the prefix: the
# interpreter's own folder for packages installed under a prefix, so that
# Debian's python3 finds it under /usr/local (lib/python3.11/dist-packages).
if(NOT DEFINED CORNERING_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c [=[
import os, sysconfig
# Debian's default scheme puts "local/" after its base (/usr): the base is the prefix's parent.
scheme = 'posix_local' if 'posix_local' in sysconfig.get_scheme_names() else 'posix_prefix'
path = sysconfig.get_path('platlib', scheme, vars={'base': '/PREFIX', 'platbase': '/PREFIX'})
print(os.path.relpath(path, '/PREFIX/local' if scheme == 'posix_local' else '/PREFIX'), end='')
]=]
    OUTPUT_VARIABLE python_dir RESULT_VARIABLE dir_status)
  if(NOT dir_status EQUAL 0 OR python_dir STREQUAL "")
    set(python_dir "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
  endif()
  set(CORNERING_PYTHON_INSTALL_DIR ${python_dir} CACHE STRING
      "Where cmake --install puts the Python package, relative to the prefix")
endif()
message(STATUS "cornering: the Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), "
               "installed into <prefix>/${CORNERING_PYTHON_INSTALL_DIR}")
set(CORNERING_PYTHON ON)
