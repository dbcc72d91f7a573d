# needlelab_core: the Qt-free simulation and control library.
add_library(needlelab_core
  version.cpp
  words.cpp
  refusal_words.cpp
  tissue/tissue.cpp
  tissue/rest_path.cpp
  tissue/tissue_motion.cpp
  solver/banded_spd.cpp
  sim/scene.cpp
  sim/bevel_rotation.cpp
  sim/scene_fields.cpp
  sim/needle_model.cpp
  sim/insertion.cpp
  phantom/phantom.cpp
  phantom/plan_safety.cpp phantom/scene_diff.cpp
  control/task.cpp
  control/settings.cpp
  control/step_fields.cpp
  control/plan.cpp
  control/sensor.cpp
  control/tip_filter.cpp
  control/target_sensor.cpp
  control/law.cpp
  control/small_qp.cpp
  control/estimators/broyden.cpp
  control/estimators/model_based.cpp
  control/estimators/predictive.cpp
  control/predictive_law.cpp
  control/registry.cpp
  control/control_run.cpp
  study/parallel.cpp
  study/study.cpp
  study/variation.cpp
  study/monte_carlo.cpp
  study/plan_report.cpp
  calibrate/calibrate.cpp
  io/atomic_file.cpp
  io/json_fields.cpp
  io/numbers.cpp
  io/phantom_file.cpp
  io/motion_json.cpp
  io/session_file.cpp
  io/measurements_csv.cpp
  io/run_csv.cpp
  io/study_files.cpp
  io/shape_csv.cpp
  io/calibration_report.cpp
  io/monte_carlo_files.cpp
  io/plan_report_csv.cpp
  io/dicom_image.cpp
)
target_include_directories(needlelab_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(needlelab_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
# Ceres Solver: the calibration's least squares (calibrate/calibrate.cpp only).
target_link_libraries(needlelab_core PRIVATE Ceres::ceres)
# DCMTK: DICOM slices as background images (io/dicom_image.cpp only).
target_link_libraries(needlelab_core PRIVATE DCMTK::dcmdata DCMTK::dcmjpeg DCMTK::dcmjpls)
target_compile_definitions(needlelab_core PRIVATE NEEDLELAB_VERSION="${PROJECT_VERSION}")
needlelab_target_options(needlelab_core)
# Position-independent for the Python module (a shared object). Without semantic
# interposition the compiler still inlines and calls the library's functions directly, as
# in the executables: the same code and the same answers.
set_target_properties(needlelab_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(needlelab_core PRIVATE -fno-semantic-interposition)

# GCC 12 takes Eigen's SSE copies of the law's up-to-4-entry vectors (4 inputs with the bevel)
# for out-of-bounds accesses of a one-object array: a known false positive with Eigen's
# fixed-capacity dynamic vectors. (Clang has no such warning.)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(control/law.cpp control/small_qp.cpp PROPERTIES
    COMPILE_OPTIONS "-Wno-array-bounds")
endif()
# needlelab_igtl: OpenIGTLink messages, a loopback server and a run served over it
# (`needlelab serve`). Its own target: nothing else in the core depends on it, and no
# OpenIGTLink header is in its public headers.
add_library(needlelab_igtl STATIC igtl/igtl_link.cpp igtl/serve.cpp igtl/streamer.cpp)
target_link_libraries(needlelab_igtl PUBLIC needlelab_core PRIVATE needlelab_openigtlink)
needlelab_target_options(needlelab_igtl)
set_target_properties(needlelab_igtl PROPERTIES POSITION_INDEPENDENT_CODE ON)
