cmake_minimum_required(VERSION 3.25)
project(NeedleLab VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(NEEDLELAB_BUILD_TESTS "Build the GoogleTest suites" ON)
option(NEEDLELAB_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(NEEDLELAB_BUILD_GUI "Build the Qt window and the needlelab executable" ON)
option(NEEDLELAB_BUILD_FUZZERS "Build the libFuzzer harnesses (clang; the fuzz preset)" OFF)
option(NEEDLELAB_WERROR "Warnings are errors on our targets (off for other compilers' builds)" ON)
set(NEEDLELAB_SANITIZE "" CACHE STRING "Sanitizers for our targets, e.g. address;undefined")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
if(NEEDLELAB_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets Charts Svg Concurrent Test)
endif()
find_package(CLI11 REQUIRED)

# Warnings as errors on our own targets only (not on Eigen, Qt or GoogleTest headers).
function(needlelab_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    -fno-math-errno)  # std::sqrt without the errno branch; results are the same
  if(NEEDLELAB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(NEEDLELAB_SANITIZE)
    list(JOIN NEEDLELAB_SANITIZE "," _san)
    # A runtime error fails the run (UBSan would otherwise report and go on).
    target_compile_options(${target} PRIVATE -fsanitize=${_san} -fno-omit-frame-pointer
      -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=${_san})
  endif()
endfunction()

# Where the bundled phantoms live, for the executable's default and for tests.
set(NEEDLELAB_PHANTOM_DIR "${CMAKE_CURRENT_SOURCE_DIR}/phantoms")

add_subdirectory(core)
if(NEEDLELAB_BUILD_GUI)
  add_subdirectory(ui)
endif()
add_subdirectory(app)
if(NEEDLELAB_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(NEEDLELAB_BUILD_TESTS OR NEEDLELAB_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()
