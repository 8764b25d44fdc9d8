# The libraries: the header-based core in include/cornering/ with its compiled
# parts here (KINSOL, continuation, vehicle and tyre files), and the outputs.
set(reference_toml ${PROJECT_SOURCE_DIR}/data/vehicles/compact_rwd.toml)
set(reference_cpp ${CMAKE_CURRENT_BINARY_DIR}/reference_vehicle_data.cpp)
add_custom_command(
  OUTPUT ${reference_cpp}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${reference_toml} -DOUTPUT=${reference_cpp}
          -DFUNCTION=reference_vehicle_toml -P ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  DEPENDS ${reference_toml} ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  COMMENT "Embedding the reference vehicle file")

configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in
               ${PROJECT_BINARY_DIR}/include/cornering/version.hpp @ONLY)

# The core: the model, the solver, the continuation, vehicle and tyre files.
add_library(cornering
  enums.cpp
  continuation/continuation.cpp
  continuation/metrics.cpp
  drivetrain/differential_law.cpp
  dynamics/simulation.cpp
  dynamics/eigenanalysis_4.cpp
  dynamics/eigenanalysis_5.cpp
  dynamics/stability.cpp
  dynamics/stability_custom.cpp
  dynamics/stability_limited_slip.cpp
  dynamics/stability_locked.cpp
  dynamics/stability_open.cpp
  gg/gg.cpp
  io/input_file.cpp
  io/text.cpp
  map/map.cpp
  map/map_custom.cpp
  map/map_limited_slip.cpp
  map/map_locked.cpp
  map/map_open.cpp
  map/map_quasi_custom.cpp
  map/map_quasi_limited_slip.cpp
  map/map_quasi_locked.cpp
  map/map_quasi_open.cpp
  steady_state/solver.cpp
  study/study.cpp
  tyres/tir_file.cpp
  tyres/tyre.cpp
  tyres/tyre_interface.cpp
  vehicle/bundled.cpp
  vehicle/model.cpp
  vehicle/vehicle_file.cpp
  ymd/ymd.cpp
  ymd/ymd_custom.cpp
  ymd/ymd_limited_slip.cpp
  ymd/ymd_locked.cpp
  ymd/ymd_open.cpp
  ymd/ymd_quasi_custom.cpp
  ymd/ymd_quasi_limited_slip.cpp
  ymd/ymd_quasi_locked.cpp
  ymd/ymd_quasi_open.cpp
  ${reference_cpp})
add_library(cornering::cornering ALIAS cornering)
target_include_directories(cornering
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(cornering PUBLIC cxx_std_17)
target_link_libraries(cornering
  PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::kinsol SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
          tomlplusplus::tomlplusplus Threads::Threads)
target_compile_options(cornering PRIVATE -Wall -Wextra -Wpedantic)
# Where data_directory() looks: the installed data folder, else the source tree's.
target_compile_definitions(cornering PRIVATE
  CORNERING_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/cornering"
  CORNERING_SOURCE_DATADIR="${PROJECT_SOURCE_DIR}/data")
set_target_properties(cornering PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The outputs: columns, CSV, JSON, output files, plots, studies. The core
# does not depend on them.
add_library(cornering_io
  io/columns.cpp
  io/table.cpp
  io/csv.cpp
  io/io_enums.cpp
  io/json.cpp
  io/output.cpp
  plot/axes.cpp
  plot/curve_table.cpp
  plot/gg_plot.cpp
  plot/gnuplot.cpp
  plot/map_plot.cpp
  plot/read_csv.cpp
  plot/script.cpp
  plot/ymd_plot.cpp)
add_library(cornering::io ALIAS cornering_io)
set_target_properties(cornering_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_link_libraries(cornering_io PUBLIC cornering PRIVATE Threads::Threads)
target_compile_options(cornering_io PRIVATE -Wall -Wextra -Wpedantic)

# Installed: the library with its export set (the package, in the top-level
# CMakeLists.txt), the public headers and the generated version.hpp.
install(TARGETS cornering cornering_io EXPORT corneringTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/cornering ${PROJECT_BINARY_DIR}/include/cornering
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
