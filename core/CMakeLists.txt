# needlelab_core: the Qt-free simulation and control library.
add_library(needlelab_core
  tissue/tissue.cpp
  tissue/rest_path.cpp
  solver/banded_spd.cpp
  sim/scene.cpp
  sim/needle_model.cpp
  sim/insertion.cpp
  control/plan.cpp
  control/controller.cpp
  study/study.cpp
  calibrate/measurements.cpp
  calibrate/calibrate.cpp
  io/atomic_file.cpp
  io/phantom_io.cpp
  io/session_io.cpp
)
target_include_directories(needlelab_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(needlelab_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
needlelab_target_options(needlelab_core)
