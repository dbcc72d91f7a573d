# The command line (CLI11, Qt-free, also linked by the CLI tests) and the executable.

add_library(needlelab_cli STATIC
  cli.cpp
  commands.cpp
  help_markdown.cpp
  commands/tip_report.cpp
  commands/insert.cpp
  commands/solve.cpp
  commands/study.cpp
  commands/merge.cpp
  commands/calibrate.cpp
  commands/session.cpp
  commands/screenshot.cpp
  commands/plot.cpp
  commands/report.cpp
  commands/serve.cpp
)
target_include_directories(needlelab_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(needlelab_cli PUBLIC needlelab_core CLI11::CLI11 PRIVATE needlelab_igtl)
target_compile_definitions(needlelab_cli PRIVATE
  NEEDLELAB_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}"
  NEEDLELAB_DATA_DIR_FROM_BIN="${NEEDLELAB_DATA_DIR_FROM_BIN}"
  NEEDLELAB_VERSION="${PROJECT_VERSION}")
needlelab_target_options(needlelab_cli)
# Linked into the Python module (a shared object) too.
set_target_properties(needlelab_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(needlelab_cli PRIVATE -fno-semantic-interposition)

if(NEEDLELAB_BUILD_GUI)
  add_executable(needlelab main.cpp)
  target_link_libraries(needlelab PRIVATE needlelab_cli needlelab_ui)
  needlelab_target_options(needlelab)
  install(TARGETS needlelab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
