# Included by the GoogleTest build (cpp/undergrowth/tests/CMakeLists.txt): the fuzz targets
# built with a plain main that replays fuzz/corpus/<target> and fuzz/regressions/<target>,
# so every input the fuzzers were seeded with or crashed on stays a test, under any compiler
# (and under the sanitizers in `make test-sanitize`).
set(_ug_fuzz ${PROJECT_SOURCE_DIR}/fuzz)
foreach(target scan map)
  add_executable(replay_fuzz_${target} ${_ug_fuzz}/fuzz_${target}.cpp ${_ug_fuzz}/replay_main.cpp)
  target_link_libraries(replay_fuzz_${target} PRIVATE undergrowth_pipeline)
  add_test(NAME FuzzReplay.${target}
           COMMAND replay_fuzz_${target} ${_ug_fuzz}/corpus/${target}
                   ${_ug_fuzz}/regressions/${target})
endforeach()
