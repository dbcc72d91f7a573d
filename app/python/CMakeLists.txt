# The needlelab Python package: <build>/python/needlelab/ (put <build>/python on PYTHONPATH),
# the compiled _needlelab beside the package's __init__.py. Installed with the rest.

set(NEEDLELAB_PYTHON_DIR "${PROJECT_BINARY_DIR}/python/needlelab")
pybind11_add_module(_needlelab MODULE bindings.cpp python_controller.cpp)
target_link_libraries(_needlelab PRIVATE needlelab_cli)
needlelab_target_options(_needlelab)
# The installed module finds share/needlelab from its own directory; a build tree's the source's.
file(RELATIVE_PATH _data_from_python "/prefix/${NEEDLELAB_PYTHON_INSTALL_DIR}/needlelab"
     "/prefix/${NEEDLELAB_INSTALL_DATADIR}")
target_compile_definitions(_needlelab PRIVATE
  NEEDLELAB_DATA_DIR_FROM_PYTHON="${_data_from_python}"
  NEEDLELAB_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(_needlelab PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${NEEDLELAB_PYTHON_DIR}")
configure_file(needlelab/__init__.py "${NEEDLELAB_PYTHON_DIR}/__init__.py" COPYONLY)

install(TARGETS _needlelab LIBRARY DESTINATION ${NEEDLELAB_PYTHON_INSTALL_DIR}/needlelab)
install(FILES needlelab/__init__.py DESTINATION ${NEEDLELAB_PYTHON_INSTALL_DIR}/needlelab)
