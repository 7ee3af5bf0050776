# libFuzzer targets for the C++ core. Not part of the normal build: configure with clang,
#   cmake -S fuzz -B build/fuzz -DCMAKE_CXX_COMPILER=clang++-14
# (the Makefile beside this file does it). The core is compiled with the same sanitizers
# and the fuzzer's coverage instrumentation.
cmake_minimum_required(VERSION 3.18)
project(undergrowth_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz/: libFuzzer needs clang (-DCMAKE_CXX_COMPILER=clang++-14)")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(UG_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)
include_directories(${UG_ROOT}/cpp)
add_subdirectory(${UG_ROOT}/cpp/undergrowth core)

foreach(target scan map)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE undergrowth_pipeline)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
