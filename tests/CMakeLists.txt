add_executable(lobatto_tests
  test_collocation_scheme.cpp
  test_order_of_accuracy.cpp
)
target_include_directories(lobatto_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lobatto_tests PRIVATE lobatto GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(lobatto_tests DISCOVERY_TIMEOUT 60)
