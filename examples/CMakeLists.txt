# Small programs that use the cornering library the way another project would.
#
# Built with the project (add_subdirectory, where cornering::cornering is the
# library target), or on their own against an installed cornering:
#
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/where/cornering/is/installed
#   cmake --build build-examples
cmake_minimum_required(VERSION 3.25)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  project(cornering_examples LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  find_package(cornering 0.1 REQUIRED)
  set(in_project FALSE)
else()
  set(in_project TRUE)
endif()

set(examples
  steady_state      # one steady state, the numbers of `cornering solve`
  handling_curve    # one handling curve through its fold, as a sweep CSV
  locked_vs_open    # the same car with a locked and an open differential
  custom_vehicle)   # a vehicle built in code, no file
foreach(example IN LISTS examples)
  add_executable(example_${example} ${example}.cpp)
  target_link_libraries(example_${example} PRIVATE cornering::cornering)
  target_compile_options(example_${example} PRIVATE -Wall -Wextra)
  if(in_project AND CORNERING_BUILD_TESTS)
    # Each example checks its own results and exits 0 only when they hold.
    add_test(NAME example.${example} COMMAND example_${example})
  endif()
endforeach()
