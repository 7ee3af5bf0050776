find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per class under test; all share the small worlds of sim_fixtures.hpp.
foreach(name primitives heightfield world sensor_model scanner truth_map)
  add_executable(test_sim_${name} test_${name}.cpp)
  target_link_libraries(test_sim_${name} PRIVATE undergrowth_sim GTest::gtest GTest::gtest_main)
  target_include_directories(test_sim_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(test_sim_${name} DISCOVERY_TIMEOUT 30)
endforeach()
