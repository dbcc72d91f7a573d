add_executable(needlelab main.cpp cli.cpp)
target_link_libraries(needlelab PRIVATE needlelab_core needlelab_ui)
target_compile_definitions(needlelab PRIVATE
  NEEDLELAB_DEFAULT_PHANTOM="${NEEDLELAB_PHANTOM_DIR}/prostate.json")
needlelab_target_options(needlelab)
