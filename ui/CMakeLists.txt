# needlelab_ui: the Qt 6 Widgets application (slice view, charts, controller panel, study).
set(CMAKE_AUTOMOC ON)
add_library(needlelab_ui
  metatypes.h
  plot/plot.h
  plot/qtcharts_plot.cpp
  run_charts.cpp
  slice_view.h
  slice_view.cpp
  sim_worker.h
  sim_worker.cpp
  main_window.h
  main_window.cpp
  calibrate_dialog.h
  calibrate_dialog.cpp
  gui_main.cpp
)
target_include_directories(needlelab_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(needlelab_ui PUBLIC needlelab_core Qt6::Widgets Qt6::Charts Qt6::Svg)
needlelab_target_options(needlelab_ui)
