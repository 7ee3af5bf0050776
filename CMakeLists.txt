# undergrowth: the C++ core (cpp/), its tests, and the Python extension (python/bindings).
# Built by scikit-build-core from pyproject.toml (`pip install .`), or directly with CMake for
# the C++ library and its tests alone (`cmake -B build -DUNDERGROWTH_BUILD_PYTHON=OFF`).
cmake_minimum_required(VERSION 3.18)
# The version is written once, in pyproject.toml.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml" _ug_version_line
     REGEX "^version = \"[0-9]+\\.[0-9]+\\.[0-9]+\"$" LIMIT_COUNT 1)
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" UNDERGROWTH_VERSION "${_ug_version_line}")
project(undergrowth VERSION ${UNDERGROWTH_VERSION} LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(UNDERGROWTH_BUILD_TESTS "Build the GoogleTest suite (needs the system googletest)" OFF)
option(UNDERGROWTH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(DEFINED SKBUILD)
  set(_ug_python_default ON)
else()
  set(_ug_python_default OFF)
endif()
option(UNDERGROWTH_BUILD_PYTHON "Build the nanobind Python extension" ${_ug_python_default})

if(UNDERGROWTH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(cpp)

if(UNDERGROWTH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(cpp/undergrowth/tests)
  add_executable(bench_scan_core bench/bench_scan_core.cpp)
  target_link_libraries(bench_scan_core PRIVATE undergrowth_scan)
  add_executable(bench_pipeline_core bench/bench_pipeline_core.cpp)
  target_link_libraries(bench_pipeline_core PRIVATE undergrowth_pipeline)
  if(TARGET undergrowth_sim)
    add_subdirectory(cpp/sim/tests)
  endif()
endif()

if(UNDERGROWTH_BUILD_PYTHON)
  add_subdirectory(python/bindings)
endif()
