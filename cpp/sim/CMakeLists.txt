# The simulator's ray casting: a tool beside the core, never linked into it. Standard C++17
# only; it shares the core's header-only enums (undergrowth/core/types.hpp), nothing else.
add_library(undergrowth_sim STATIC
  heightfield.cpp
  heightfield_march.cpp
  object_grid.cpp
  primitives.cpp
  scanner.cpp
  sensor_model.cpp
  truth_map.cpp
  world.cpp
)
target_include_directories(undergrowth_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/cpp>)
target_compile_options(undergrowth_sim PRIVATE -Wall -Wextra -Wpedantic -fno-math-errno)
add_library(undergrowth::sim ALIAS undergrowth_sim)
# Its GoogleTest suite (tests/) is added by the root CMakeLists.txt, after enable_testing().
