add_executable(lobatto_tests
  test_collocation_scheme.cpp
)
target_link_libraries(lobatto_tests PRIVATE lobatto GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(lobatto_tests DISCOVERY_TIMEOUT 60)
