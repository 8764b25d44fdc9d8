# The `cornering` command line, a thin layer over the library: every source
# but main.cpp in a static library that the executable and the command-line
# fuzzer (fuzz/) both link.
add_library(cornering_cli_lib STATIC
  app.cpp
  cli/failure.cpp
  cli/files.cpp
  cli/options.cpp
  cli/progress.cpp
  cli/shards.cpp
  cli/signals.cpp
  coeffs.cpp
  metrics.cpp
  paper.cpp
  plot.cpp
  simulate.cpp
  solve.cpp
  sweep.cpp
  tyre.cpp
  vehicle.cpp
  merge.cpp
  gg.cpp
  map.cpp
  ymd.cpp)
target_include_directories(cornering_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cornering_cli_lib PUBLIC cornering::cornering cornering::io CLI11::CLI11)
target_compile_options(cornering_cli_lib PRIVATE -Wall -Wextra -Wpedantic)

add_executable(cornering_cli main.cpp)
set_target_properties(cornering_cli PROPERTIES OUTPUT_NAME cornering)
target_link_libraries(cornering_cli PRIVATE cornering_cli_lib)
target_compile_options(cornering_cli PRIVATE -Wall -Wextra -Wpedantic)

install(TARGETS cornering_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
