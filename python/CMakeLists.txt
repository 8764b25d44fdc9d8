# The Python package `cornering` (pybind11): the extension _cornering and the
# package around it, laid out in the build tree as it is installed, so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import cornering"
# works after the build. Included by the top-level CMakeLists.txt when
# CORNERING_BUILD_PYTHON is ON and Python and pybind11 are found.
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/cornering)

pybind11_add_module(_cornering NO_EXTRAS
  src/module.cpp
  src/vehicle.cpp
  src/calls.cpp
  src/diagrams.cpp
  src/column_arrays.cpp)
target_link_libraries(_cornering PRIVATE cornering::cornering cornering::io)
target_compile_options(_cornering PRIVATE -Wall -Wextra)
set_target_properties(_cornering PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})

# The pure-Python half and the type stub, beside the extension.
foreach(file __init__.py __init__.pyi py.typed)
  configure_file(cornering/${file} ${package_dir}/${file} COPYONLY)
endforeach()

install(TARGETS _cornering LIBRARY DESTINATION ${CORNERING_PYTHON_INSTALL_DIR}/cornering COMPONENT python)
install(FILES cornering/__init__.py cornering/__init__.pyi cornering/py.typed
  DESTINATION ${CORNERING_PYTHON_INSTALL_DIR}/cornering COMPONENT python)
