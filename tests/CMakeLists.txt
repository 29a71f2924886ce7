add_executable(lobatto_tests
  test_collocation_scheme.cpp
  test_order_of_accuracy.cpp
  test_derivatives.cpp
  test_published_optima.cpp
  test_propagate.cpp
  test_lunar_model.cpp
  test_lunar_transfer.cpp
  test_solvers.cpp
)
target_include_directories(lobatto_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lobatto_tests PRIVATE lobatto GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(lobatto_tests DISCOVERY_TIMEOUT 60)

# The command line, end to end. The solution-format validator lives in ../shared/tools.
set(LOBATTO_VALIDATOR "${PROJECT_SOURCE_DIR}/../shared/tools/validate-solution.py" CACHE FILEPATH
    "validate-solution.py from the shared folder")
add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:lobatto_cli> ${LOBATTO_VALIDATOR})
