add_executable(lobatto_tests
  test_collocation_layout.cpp
  test_collocation_scheme.cpp
  test_collocation_kernels.cpp
  test_order_of_accuracy.cpp
  test_derivatives.cpp
  test_published_optima.cpp
  test_problem_library.cpp
  test_propagate.cpp
  test_lunar_model.cpp
  test_lunar_dynamics.cpp
  test_non_finite.cpp
  test_lunar_transfer.cpp
  test_refine.cpp
  test_costates.cpp
  test_dense_output.cpp
  test_guesses.cpp
  test_solvers.cpp
  test_fuzz_inputs.cpp
  test_periodic_controls.cpp
  test_phase_builder.cpp
  test_second_order_jet.cpp
  test_parallel_for.cpp
  test_input_subset.cpp
  test_expression_tape.cpp
  test_problem_files.cpp
  test_setting_domain.cpp
  test_provenance.cpp
  test_callback_constants.cpp
  test_control_end_bounds.cpp
  test_control_smoothness.cpp
  test_algebraic_variables.cpp
  test_integral_constraints.cpp
  test_warm_starts.cpp
  # The tutorial's problem, which the Python example restates (test_problem_files.cpp).
  ${PROJECT_SOURCE_DIR}/docs/examples/double_integrator/double_integrator.cpp
  # docs/multi-phase.md's worked example, solved by test_multi_phase_example.cpp.
  test_multi_phase_example.cpp
  ${PROJECT_SOURCE_DIR}/docs/examples/burn_coast_burn/burn_coast_burn.cpp
)
# compat/: the old header paths, which the tests (written against them) keep using.
target_include_directories(lobatto_tests PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/compat)
target_compile_definitions(lobatto_tests PRIVATE LOBATTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lobatto_tests PRIVATE lobatto GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(lobatto_tests DISCOVERY_TIMEOUT 60)
if(LOBATTO_SANITIZE)
  # The sanitizers' options and leak suppressions (cmake/Sanitizers.cmake) for every discovered
  # test, set by a script ctest reads after the discovered list (gtest_discover_tests' own
  # PROPERTIES would split the list-valued ENVIRONMENT into separate arguments).
  set(LOBATTO_SANITIZE_SCRIPT "${CMAKE_CURRENT_BINARY_DIR}/lobatto_tests_sanitize.cmake")
  file(WRITE "${LOBATTO_SANITIZE_SCRIPT}"
       "if(lobatto_tests_TESTS)\n"
       "  set_tests_properties(\${lobatto_tests_TESTS} PROPERTIES ENVIRONMENT [==[${LOBATTO_SANITIZE_ENV}]==])\n"
       "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${LOBATTO_SANITIZE_SCRIPT}")
endif()

# The command line, end to end. Solutions are checked by the repository's own
# tests/tools/check_solution.py, and by ../shared/tools/validate-solution.py as well where a checkout
# has it beside it (a clone with nothing beside it passes without).
set(LOBATTO_CHECK_SOLUTION "${CMAKE_CURRENT_SOURCE_DIR}/tools/check_solution.py")
set(LOBATTO_VALIDATOR "${PROJECT_SOURCE_DIR}/../shared/tools/validate-solution.py" CACHE FILEPATH
    "validate-solution.py from the shared folder (optional)")
add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:lobatto_cli> ${LOBATTO_CHECK_SOLUTION} ${LOBATTO_VALIDATOR})
# lobatto sweep on one machine (worker processes, resume, crashes, Ctrl-C), end to end.
add_test(NAME sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep.sh $<TARGET_FILE:lobatto_cli> ${LOBATTO_CHECK_SOLUTION} ${LOBATTO_VALIDATOR})
set_tests_properties(sweep PROPERTIES TIMEOUT 180)
# The same grid under mpirun gives the same rows as the local run (only with MPI support).
if(LOBATTO_WITH_MPI)
  add_test(NAME sweep_mpi COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep_mpi.sh $<TARGET_FILE:lobatto_cli> ${MPIEXEC_EXECUTABLE})
  set_tests_properties(sweep_mpi PROPERTIES TIMEOUT 180)
endif()
# plot, compare and solve --plot (gnuplot), end to end.
add_test(NAME blas COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_blas.sh $<TARGET_FILE:lobatto_cli> $<TARGET_FILE:lobatto>)
add_test(NAME plot_compare COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_plot_compare.sh $<TARGET_FILE:lobatto_cli>)
set_tests_properties(plot_compare PROPERTIES TIMEOUT 120)
# The HTML reports of solve --report, report, compare and sweep, opened in headless Chromium
# (installed by scripts/install-deps.sh; missing, the test fails and says so).
add_test(NAME report COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report/test_report.sh $<TARGET_FILE:lobatto_cli>)
set_tests_properties(report PROPERTIES TIMEOUT 180)

# The installed package and the out-of-tree example (docs/examples/double_integrator) built
# against it. Needs the build tree built (ctest's caller does that).
add_test(NAME install_and_example
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install_and_example.sh ${CMAKE_COMMAND}
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER} "${CMAKE_CXX_COMPILER_LAUNCHER}")
set_tests_properties(install_and_example PROPERTIES TIMEOUT 240)

# A wrong callback signature gives one readable error (static_asserts in framework/phase.h, problem.h).
add_test(NAME compile_errors COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compile_errors/check.sh ${CMAKE_CXX_COMPILER} ${PROJECT_SOURCE_DIR})

# docs/cli.md and the helps print the same options.
add_test(NAME cli_doc
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/test_cli_doc.sh $<TARGET_FILE:lobatto_cli> ${PROJECT_SOURCE_DIR}/docs/cli.md)

if(LOBATTO_SANITIZE)
  set_tests_properties(cli sweep plot_compare report install_and_example cli_doc PROPERTIES ENVIRONMENT "${LOBATTO_SANITIZE_ENV}")
  if(TEST sweep_mpi)
    # Open MPI's dlopen()ed components leak at exit and cannot be symbolised (LSan shows
    # "<unknown module>"), so no suppression can name them: leak checking is off for this test
    # only; address and undefined-behaviour checks stay on.
    string(REPLACE "detect_leaks=1" "detect_leaks=0" LOBATTO_SANITIZE_ENV_NO_LEAKS "${LOBATTO_SANITIZE_ENV}")
    set_tests_properties(sweep_mpi PROPERTIES ENVIRONMENT "${LOBATTO_SANITIZE_ENV_NO_LEAKS}")
  endif()
endif()

# The repository's own checkers (solution format, manifests, layers) find the defects they are for.
add_test(NAME check_solution COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tools)

# No file includes a header from a layer above its own (tests/tools/check_layers.py, whose own
# tests are in the check_solution run above).
add_test(NAME layers COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_layers.py ${PROJECT_SOURCE_DIR})
# Every C++ file formatted as .clang-format says (scripts/check-format.sh --fix rewrites them).
add_test(NAME format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
# The core's functions within .clang-tidy's size limits, or on the shrinking list of exceptions.
add_test(NAME tidy COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-tidy.sh ${PROJECT_BINARY_DIR})
