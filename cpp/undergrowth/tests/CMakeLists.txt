find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per class under test; all share the scan fixtures.
foreach(name config column fast_math ground scan_analyzer vegetation terrain clustering surface
        pose grid_map sector_map pipeline bad_input wavefront)
  add_executable(test_${name} test_${name}.cpp)
  target_link_libraries(test_${name} PRIVATE undergrowth_pipeline undergrowth_plan GTest::gtest GTest::gtest_main)
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 30)
endforeach()
include(${PROJECT_SOURCE_DIR}/fuzz/replay.cmake)
