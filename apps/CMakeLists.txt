# The `cornering` command line, a thin layer over the library.
add_executable(cornering_cli
  main.cpp
  cli.cpp
  coeffs.cpp
  paper.cpp
  plot.cpp
  solve.cpp
  sweep.cpp)
set_target_properties(cornering_cli PROPERTIES OUTPUT_NAME cornering)
target_link_libraries(cornering_cli PRIVATE cornering::cornering CLI11::CLI11)
target_compile_options(cornering_cli PRIVATE -Wall -Wextra -Wpedantic)
