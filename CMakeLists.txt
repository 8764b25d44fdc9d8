cmake_minimum_required(VERSION 3.25)
# The version lives here and nowhere else: it reaches the code through
# cornering/version.hpp and the package through its version file.
project(cornering VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Steady-state cornering of vehicles with a locked, open or limited-slip differential or a law of your own (SUNDIALS KINSOL and CVODE)")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CORNERING_BUILD_TESTS "Build the Catch2 test suite" ON)
option(CORNERING_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)
option(CORNERING_BUILD_EXAMPLES "Build the programs in examples/ with the project" ON)
# The Python package `cornering` (python/): built when Python 3 with numpy and
# pybind11 are found, skipped with a message otherwise (cmake/CorneringPython.cmake).
option(CORNERING_BUILD_PYTHON "Build the Python module (pybind11) when Python and pybind11 are found" ON)
option(CORNERING_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The libFuzzer targets in fuzz/ need clang: CXX=clang++ cmake -DCORNERING_BUILD_FUZZERS=ON ...
# They instrument the whole build for coverage and imply CORNERING_SANITIZE.
option(CORNERING_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only: CXX=clang++)" OFF)

if(CORNERING_SANITIZE OR CORNERING_BUILD_FUZZERS)
  # Every report is fatal (-fno-sanitize-recover), and libstdc++ checks its own bounds.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -D_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CORNERING_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CORNERING_BUILD_FUZZERS needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS kinsol cvode nvecserial sunmatrixdense sunlinsoldense)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(src)
add_subdirectory(apps)
include(cmake/CorneringPython.cmake)
if(CORNERING_PYTHON)
  add_subdirectory(python)
endif()
if(CORNERING_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(CORNERING_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(CORNERING_PYTHON)
    add_subdirectory(tests/python)
  endif()
endif()
if(CORNERING_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(CORNERING_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

include(cmake/CorneringInstall.cmake)
