cmake_minimum_required(VERSION 3.25)

# The version lives in include/vic/vic_version.h alone; parse it here.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/vic/vic_version.h" _vic_version_lines
     REGEX "^#define VIC_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
foreach(_line IN LISTS _vic_version_lines)
  string(REGEX MATCH "VIC_VERSION_(MAJOR|MINOR|PATCH) ([0-9]+)" _ "${_line}")
  set(VIC_VERSION_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
endforeach()

project(vic
  VERSION ${VIC_VERSION_MAJOR}.${VIC_VERSION_MINOR}.${VIC_VERSION_PATCH}
  DESCRIPTION "Camera-IMU calibration: extrinsics, time shift, IMU intrinsics and their uncertainty"
  LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(VIC_BUILD_TESTS "Build the test suite" ON)
option(VIC_BUILD_BENCHMARKS "Build the benchmarks (tests/bench; the bench target runs them)" ON)
option(VIC_BUILD_TOOLS "Build the vic command line" ON)
option(VIC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VIC_BUILD_PYTHON "Build the Python module (bindings/python; pip install . sets it)" OFF)

# pip install . (scikit-build-core) compiles the engine a second time: let ccache serve it.
if(SKBUILD AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(VIC_CCACHE ccache)
  if(VIC_CCACHE)
    set(CMAKE_C_COMPILER_LAUNCHER ${VIC_CCACHE})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${VIC_CCACHE})
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(VicDependencies)

if(VIC_SANITIZE)
  # -O1 keeps Eigen-heavy tests fast enough under the sanitizers; asserts stay on (no NDEBUG).
  # -fno-sanitize=enum: the C ABI receives enum parameters from C callers as plain ints and
  # range-checks them (the C test passes out-of-range values on purpose); C++'s narrower enum
  # value range does not apply to values coming from C. Every other UBSan check stays on.
  # -g1 (line tables, no variable info): the sanitizers' reports keep file:line, and the build takes
  # about half the time of -g (measured on batch_ml.cpp: 64 s against 121 s).
  add_compile_options(-O1 -g1 -fsanitize=address,undefined -fno-sanitize=enum -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(lib)
if(VIC_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(VIC_BUILD_PYTHON)
  add_subdirectory(bindings/python)
endif()
if(VIC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(VicInstall)
