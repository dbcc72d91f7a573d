if(NEEDLELAB_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)

  # Where the tests' programs keep settings and data (the window's recovery/ folder, which
  # `needlelab screenshot` runs), never the user's home.
  set(NEEDLELAB_TEST_ENV
    "XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/ui-config;XDG_DATA_HOME=${CMAKE_CURRENT_BINARY_DIR}/ui-data")

  # One GoogleTest executable per module, discovered into ctest.
  function(needlelab_add_test name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE needlelab_core GTest::gtest_main)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE
      NEEDLELAB_PHANTOM_DIR="${NEEDLELAB_PHANTOM_DIR}")
    needlelab_target_options(${name})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${NEEDLELAB_TEST_ENV}")
  endfunction()

  # The study's tests (the study runner's and the Monte-Carlo campaign's worker threads) are
  # built in every tree; the others run no threads of their own, so the tsan tree leaves them
  # out (NEEDLELAB_THREADED_TESTS_ONLY).
  needlelab_add_test(study_test core/study/study_test.cpp core/study/variation_test.cpp
    core/study/monte_carlo_test.cpp)
  if(NOT NEEDLELAB_THREADED_TESTS_ONLY)
    needlelab_add_test(tissue_test core/tissue/tissue_test.cpp core/tissue/rest_path_test.cpp)
    needlelab_add_test(solver_test core/solver/banded_spd_test.cpp)
    needlelab_add_test(sim_test core/sim/needle_model_test.cpp core/sim/insertion_test.cpp
      core/sim/jacobian_test.cpp)
    needlelab_add_test(control_test core/control/plan_test.cpp core/control/registry_test.cpp
      core/control/law_test.cpp core/control/law_constraints_test.cpp core/control/small_qp_test.cpp
      core/control/control_run_test.cpp
      core/control/estimators/broyden_test.cpp core/control/sensor_test.cpp
      core/control/tip_filter_test.cpp)
    needlelab_add_test(calibrate_test core/calibrate/calibrate_test.cpp)
    needlelab_add_test(phantom_test core/phantom/plan_safety_test.cpp)
    needlelab_add_test(io_test core/io/phantom_file_test.cpp core/io/atomic_file_test.cpp core/io/hostile_input_test.cpp
      core/io/session_file_test.cpp core/io/measurements_csv_test.cpp core/io/numbers_test.cpp
      core/io/dicom_image_test.cpp)
    target_link_libraries(io_test PRIVATE DCMTK::dcmdata)  # the test writes its own DICOM files
  endif()

  # The core compiled again with Eigen's allocation guard, for the no-allocation test. Not in
  # the sanitizer trees: what it checks does not depend on the instrumentation, and a second
  # sanitized core would lengthen their builds by a third.
  if(NEEDLELAB_BUILD_NOMALLOC_TEST)
    # Only the parts it runs (model, solver, control): the files, the study and the
    # calibration would double the dev build's longest stretch for nothing it tests.
    get_target_property(_core_sources needlelab_core SOURCES)
    list(FILTER _core_sources EXCLUDE REGEX "^(io|study|calibrate)/")
    list(APPEND _core_sources io/numbers.cpp io/json_fields.cpp io/phantom_file.cpp io/atomic_file.cpp)
    list(TRANSFORM _core_sources PREPEND ${PROJECT_SOURCE_DIR}/core/)
    add_library(needlelab_core_nomalloc STATIC ${_core_sources})
    target_include_directories(needlelab_core_nomalloc PUBLIC ${PROJECT_SOURCE_DIR}/core)
    target_link_libraries(needlelab_core_nomalloc PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                          Threads::Threads)
    # Eigen's guard is an eigen_assert: keep assertions on whatever the build type.
    target_compile_definitions(needlelab_core_nomalloc PUBLIC EIGEN_RUNTIME_NO_MALLOC
                               PRIVATE NEEDLELAB_VERSION="${PROJECT_VERSION}")
    target_compile_options(needlelab_core_nomalloc PUBLIC -UNDEBUG)
    needlelab_target_options(needlelab_core_nomalloc)
    add_executable(no_malloc_test core/sim/no_malloc_test.cpp)
    target_link_libraries(no_malloc_test PRIVATE needlelab_core_nomalloc GTest::gtest_main)
    target_include_directories(no_malloc_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(no_malloc_test PRIVATE NEEDLELAB_PHANTOM_DIR="${NEEDLELAB_PHANTOM_DIR}")
    needlelab_target_options(no_malloc_test)
    gtest_discover_tests(no_malloc_test DISCOVERY_TIMEOUT 60)
  endif()

  # The executable's tests: they need the window (the tsan preset builds without it).
  if(NEEDLELAB_BUILD_GUI)
  # GUI tests: real widgets, offscreen, settings kept out of the user's home.
  add_executable(ui_test ui/main_window_test.cpp)
  target_link_libraries(ui_test PRIVATE needlelab_ui GTest::gtest Qt6::Test Qt6::Svg)
  target_compile_definitions(ui_test PRIVATE NEEDLELAB_PHANTOM_DIR="${NEEDLELAB_PHANTOM_DIR}"
                           NEEDLELAB_VERSION_FOR_TESTS="${PROJECT_VERSION}")
  needlelab_target_options(ui_test)
  gtest_discover_tests(ui_test DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT
      "QT_QPA_PLATFORM=offscreen;${NEEDLELAB_TEST_ENV}")

  needlelab_add_test(cli_test app/cli_test.cpp)
  target_link_libraries(cli_test PRIVATE needlelab_cli)
  add_dependencies(cli_test needlelab)
  target_compile_definitions(cli_test PRIVATE
    NEEDLELAB_EXE="$<TARGET_FILE:needlelab>"
    NEEDLELAB_VERSION="${PROJECT_VERSION}"
    NEEDLELAB_DEFAULT_PHANTOM="${NEEDLELAB_PHANTOM_DIR}/prostate.json")

  # resources/: the bundled examples are current and render; the desktop files validate.
  add_test(NAME resources.examples_current_and_rendered
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resources/examples_test.sh
                   $<TARGET_FILE:needlelab> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/examples_test)
  set_tests_properties(resources.examples_current_and_rendered PROPERTIES
    ENVIRONMENT "${NEEDLELAB_TEST_ENV}" TIMEOUT 300)
  # The Python module against the command line (pytest).
  if(NEEDLELAB_BUILD_PYTHON)
    add_test(NAME python.pytest
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.pytest PROPERTIES TIMEOUT 300 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;NEEDLELAB_EXE=$<TARGET_FILE:needlelab>;NEEDLELAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg;${NEEDLELAB_TEST_ENV}")
  endif()
  add_test(NAME resources.desktop_entry_and_metainfo_validate
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resources/desktop_files_test.sh
                   ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION})
  endif()
endif()

if(NEEDLELAB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
