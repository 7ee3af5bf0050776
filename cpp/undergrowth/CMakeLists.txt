# The core library: standard C++17 only. One small static target per stage.
add_library(undergrowth_core STATIC
  core/config.cpp
  core/pose.cpp
)
target_include_directories(undergrowth_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/cpp>)
target_compile_options(undergrowth_core PRIVATE -Wall -Wextra -Wpedantic)

add_library(undergrowth_scan STATIC
  scan/clustering.cpp
  scan/column.cpp
  scan/column_data.cpp
  scan/dbscan.cpp
  scan/rating.cpp
  scan/ground.cpp
  scan/surface.cpp
  scan/terrain.cpp
  scan/vegetation.cpp
  scan/scan_result.cpp
  scan/scan_analyzer.cpp
)
target_link_libraries(undergrowth_scan PUBLIC undergrowth_core)
target_compile_options(undergrowth_scan PRIVATE -Wall -Wextra -Wpedantic)

add_library(undergrowth_memory STATIC
  memory/grid_map.cpp
  memory/layers.cpp
  memory/map_update.cpp
  memory/summary.cpp
  memory/voxels.cpp
)
target_link_libraries(undergrowth_memory PUBLIC undergrowth_core)
target_compile_options(undergrowth_memory PRIVATE -Wall -Wextra -Wpedantic)

add_library(undergrowth_sensors STATIC sensors/sector_map.cpp)
target_link_libraries(undergrowth_sensors PUBLIC undergrowth_memory)
target_compile_options(undergrowth_sensors PRIVATE -Wall -Wextra -Wpedantic)

add_library(undergrowth_pipeline STATIC pipeline/pipeline.cpp)
target_link_libraries(undergrowth_pipeline PUBLIC undergrowth_scan undergrowth_memory undergrowth_sensors)
target_compile_options(undergrowth_pipeline PRIVATE -Wall -Wextra -Wpedantic)

add_library(undergrowth_plan STATIC plan/wavefront.cpp)
target_link_libraries(undergrowth_plan PUBLIC undergrowth_core)
target_compile_options(undergrowth_plan PRIVATE -Wall -Wextra -Wpedantic)

add_library(undergrowth::core ALIAS undergrowth_core)
add_library(undergrowth::scan ALIAS undergrowth_scan)
