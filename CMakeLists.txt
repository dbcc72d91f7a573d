cmake_minimum_required(VERSION 3.25)
project(NeedleLab VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(NEEDLELAB_BUILD_TESTS "Build the GoogleTest suites" ON)
option(NEEDLELAB_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(NEEDLELAB_BUILD_NOMALLOC_TEST
       "Build the no-allocation test (the core compiled a second time; off in the sanitizer trees)" ON)
option(NEEDLELAB_THREADED_TESTS_ONLY
       "Build only the tests of the code that runs threads, the study's (the tsan tree)" OFF)
option(NEEDLELAB_BUILD_GUI "Build the Qt window and the needlelab executable" ON)
option(NEEDLELAB_BUILD_FUZZERS "Build the libFuzzer harnesses (clang; the fuzz preset)" OFF)
option(NEEDLELAB_BUILD_PYTHON "Build the needlelab Python module (pybind11, NumPy) into <build>/python" ON)
option(NEEDLELAB_WERROR "Warnings are errors on our targets (off for other compilers' builds)" ON)
set(NEEDLELAB_SANITIZE "" CACHE STRING "Sanitizers for our targets, e.g. address;undefined")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
if(NEEDLELAB_BUILD_GUI)
  # LinguistTools: lupdate and lrelease (qt6-tools-dev, qt6-l10n-tools), for ui/ and a test.
  find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets Charts Svg Concurrent Test LinguistTools)
endif()
find_package(CLI11 REQUIRED)
find_package(Ceres 2.1 REQUIRED)  # SubsetManifold
find_package(DCMTK REQUIRED CONFIG)
# OpenIGTLink (Debian's libopenigtlink-dev): `needlelab serve` (core/igtl/, its own target).
find_package(OpenIGTLink REQUIRED NO_MODULE)  # its config has no version file: checked here
if(OpenIGTLink_PROTOCOL_VERSION VERSION_LESS 2)
  message(FATAL_ERROR "OpenIGTLink ${OpenIGTLink_VERSION_MAJOR}.${OpenIGTLink_VERSION_MINOR}: protocol version 2 needed")
endif()
find_library(NEEDLELAB_OPENIGTLINK_LIBRARY OpenIGTLink HINTS ${OpenIGTLink_LIBRARY_DIRS} REQUIRED)
add_library(needlelab_openigtlink INTERFACE IMPORTED)
target_include_directories(needlelab_openigtlink SYSTEM INTERFACE ${OpenIGTLink_INCLUDE_DIRS})
target_link_libraries(needlelab_openigtlink INTERFACE ${NEEDLELAB_OPENIGTLINK_LIBRARY})
if(NEEDLELAB_BUILD_PYTHON)
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  math(EXPR NEEDLELAB_PYTHON_NEXT_MINOR "${Python3_VERSION_MINOR} + 1")
endif()

# Warnings as errors on our own targets only (not on Eigen, Qt or GoogleTest headers).
function(needlelab_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    -fno-math-errno   # std::sqrt without the errno branch; results are the same
    -ffp-contract=off)  # no fused multiply-add where a -march allows it: the packed and the
                        # scalar tissue response (core/tissue/tissue_pair.h) round alike
  if(NEEDLELAB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      # GCC 12 at -O3 sees overlapping copies and uninitialised members in libstdc++'s own
      # string code (known false positives, e.g. GCC bug 105329): printed, not errors, in
      # the release tree (-O3; it builds the tests too, for the result scripts).
      target_compile_options(${target} PRIVATE
        $<$<CONFIG:Release>:-Wno-error=restrict>
        $<$<CONFIG:Release>:-Wno-error=maybe-uninitialized>)
    endif()
  endif()
  if(NEEDLELAB_SANITIZE)
    list(JOIN NEEDLELAB_SANITIZE "," _san)
    # A runtime error fails the run (UBSan would otherwise report and go on).
    target_compile_options(${target} PRIVATE -fsanitize=${_san} -fno-omit-frame-pointer
      -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=${_san})
    if("address" IN_LIST NEEDLELAB_SANITIZE)
      # Under ASan, Eigen stops trusting malloc's 16-byte alignment and over-allocates by
      # hand; Ceres (a library built without ASan) frees such blocks with plain free, which
      # ASan reports as a bad free. Trust malloc as Ceres does (glibc and ASan align to 16).
      target_compile_definitions(${target} PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)
    endif()
  endif()
endfunction()

# Where the bundled phantoms live, for the executable's default and for tests.
set(NEEDLELAB_PHANTOM_DIR "${CMAKE_CURRENT_SOURCE_DIR}/phantoms")

# The install layout (docs/USER_GUIDE.md, "Install"): bin/needlelab, share/needlelab/{phantoms,examples},
# the desktop entry, icons and metainfo, and the Python module. The installed program finds
# share/needlelab from its own path, so the prefix may move (a package, a copy).
include(GNUInstallDirs)
set(NEEDLELAB_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/needlelab")
file(RELATIVE_PATH NEEDLELAB_DATA_DIR_FROM_BIN "/prefix/${CMAKE_INSTALL_BINDIR}"
     "/prefix/${NEEDLELAB_INSTALL_DATADIR}")
set(NEEDLELAB_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where the Python package goes under the prefix (Debian's layout by default)")

add_subdirectory(core)
if(NEEDLELAB_BUILD_GUI)
  add_subdirectory(ui)
endif()
add_subdirectory(app)
if(NEEDLELAB_BUILD_PYTHON)
  add_subdirectory(app/python)
endif()
add_subdirectory(resources)
add_subdirectory(packaging)
if(NEEDLELAB_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(NEEDLELAB_BUILD_TESTS OR NEEDLELAB_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()

# `cpack -G DEB` in a build tree: needlelab_<version>_<arch>.deb (docs/USER_GUIDE.md, "Install").
set(CPACK_PACKAGE_NAME "needlelab")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_VENDOR "NeedleLab")
set(CPACK_PACKAGE_CONTACT "NeedleLab developers <needlelab@users.noreply.github.com>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Simulate and steer bevel-tip biopsy needles")
# Lines of at most 80 characters (lintian's extended-description-line-too-long); CPack
# indents each by one space.
set(CPACK_PACKAGE_DESCRIPTION
    "NeedleLab simulates a bevel-tip needle that passes through a movable template\n\
into layered, strain-hardening tissue, and steers it with data-driven and\n\
mechanics-based resolved-rate controllers. A Qt window, a command line and a\n\
Python module.")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # dependencies from the binaries (dpkg-shlibdeps)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS OFF)
# What dpkg-shlibdeps cannot see: Qt's platform plugins (the window), and the Python module's
# interpreter (its ABI: this minor version) and NumPy.
set(_needlelab_depends "")
if(NEEDLELAB_BUILD_GUI)
  list(APPEND _needlelab_depends "qt6-qpa-plugins")
  # Qt's own words (file dialogs, Cancel) in the window's language; its own are compiled in.
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "qt6-translations-l10n")
endif()
if(NEEDLELAB_BUILD_PYTHON)
  list(APPEND _needlelab_depends
       "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR})"
       "python3 (<< ${Python3_VERSION_MAJOR}.${NEEDLELAB_PYTHON_NEXT_MINOR})" "python3-numpy")
endif()
list(JOIN _needlelab_depends ", " CPACK_DEBIAN_PACKAGE_DEPENDS)
set(CPACK_STRIP_FILES ON)
include(CPack)
