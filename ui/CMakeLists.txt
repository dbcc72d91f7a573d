# needlelab_ui: the Qt 6 Widgets application (slice view, charts, panels, study).
set(CMAKE_AUTOMOC ON)
find_package(Qt6 REQUIRED COMPONENTS Concurrent LinguistTools)  # LinguistTools: qt6-tools-dev, qt6-l10n-tools
# The icons and the bundled example sessions (resources/needlelab.qrc), compiled in; the
# library is static, so the window calls Q_INIT_RESOURCE(needlelab) once.
qt_add_resources(needlelab_rcc ${PROJECT_SOURCE_DIR}/resources/needlelab.qrc)
add_library(needlelab_ui
  metatypes.h
  plot/plot.h
  plot/qtcharts_plot.cpp
  plot/legend.h
  plot/legend.cpp
  plot/figure_options.cpp
  run_charts.cpp
  slice_view.h
  slice_view.cpp
  slice_view_decorations.cpp
  sim_worker.h
  sim_worker.cpp
  document.h
  document.cpp
  field_words.h
  field_words.cpp
  core_words.h
  core_words.cpp
  core_words_list.cpp
  background_job.h
  background_job.cpp
  dialogs.h
  dialogs.cpp
  panels/table_refill.h
  panels/targets_panel.h
  panels/targets_panel.cpp
  panels/phantom_editor.h
  panels/phantom_editor.cpp
  panels/controller_panel.h
  panels/controller_panel.cpp
  panels/pick_list.h
  panels/pick_list.cpp
  panels/study_panel.h
  panels/study_panel.cpp
  panels/robustness_panel.h
  panels/robustness_panel.cpp
  panels/charts_panel.h
  panels/charts_panel.cpp
  panels/panel_factories.h
  panels/panel_factories.cpp
  main_window.h
  main_window.cpp
  scenario_menu.h
  scenario_menu.cpp
  simulation_presenter.h
  simulation_presenter.cpp
  session_controller.h
  session_controller.cpp
  export_service.h
  export_service.cpp
  slice_image_editor.h
  slice_image_editor.cpp
  help.h
  help.cpp
  calibrate_dialog.h
  calibrate_dialog.cpp
  igtl_server_dialog.h
  igtl_server_dialog.cpp
  render_file.h
  render_file.cpp
  plan_report_pdf.h
  plan_report_pdf.cpp
  theme.h
  theme.cpp
  slice_image.h
  slice_image.cpp
  campaign_plots.h
  campaign_plots.cpp
  gui_main.cpp
  gui_hooks.cpp
  ${needlelab_rcc}
)
target_include_directories(needlelab_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(needlelab_ui PRIVATE needlelab_igtl)
target_link_libraries(needlelab_ui PUBLIC needlelab_core Qt6::Widgets Qt6::Charts Qt6::Svg
                      Qt6::Concurrent)
target_compile_definitions(needlelab_ui PRIVATE NEEDLELAB_VERSION="${PROJECT_VERSION}")
needlelab_target_options(needlelab_ui)

# The window's translations (resources/translations/needlelab_<lang>.ts), compiled to .qm and
# embedded under :/i18n. `cmake --build --preset dev --target update_translations` runs
# lupdate over the library's sources and refreshes the .ts files (docs/USER_GUIDE.md).
qt_add_translations(needlelab_ui
  TS_FILES ${PROJECT_SOURCE_DIR}/resources/translations/needlelab_de.ts
  RESOURCE_PREFIX /i18n
  LUPDATE_OPTIONS -locations none -no-obsolete)
