# `cmake --install build --prefix PREFIX` installs
#   PREFIX/include/lobatto/: the public headers listed below (relative paths kept:
#     #include "framework/problem_registry.h"),
#   PREFIX/lib/liblobatto.so, PREFIX/bin/lobatto (RPATH $ORIGIN/../lib),
#   PREFIX/lib/cmake/lobatto/: find_package(lobatto CONFIG REQUIRED) -> target lobatto::lobatto,
#     which re-finds the public dependencies (Eigen3, Ceres, nlohmann_json, Boost headers).
# Ipopt and NLopt are PRIVATE: liblobatto.so records them (DT_NEEDED) and the exported target
# does not name them, so a consumer needs their shared libraries installed, not their CMake files.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The headers need C++20 (templated lambdas, <numbers>): say so in the exported target, since
# CMAKE_CXX_STANDARD does not propagate to consumers.
target_compile_features(lobatto PUBLIC cxx_std_20)

set(LOBATTO_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/lobatto" CACHE STRING
    "where lobattoConfig.cmake is installed, relative to the prefix")

# The installed executable finds the installed library next to it, wherever the prefix is.
file(RELATIVE_PATH _lobatto_bin_to_lib "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(lobatto_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${_lobatto_bin_to_lib}")
unset(_lobatto_bin_to_lib)

install(TARGETS lobatto EXPORT lobattoTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS lobatto_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The public headers: what a problem author and a driver need (docs/architecture.md). Everything
# else (the collocation NLP, the back ends' classes, the commands' parts) stays internal, so it
# can change without changing the API. The install test compiles every installed header alone.
set(LOBATTO_PUBLIC_HEADERS
  framework/autodiff.h framework/dense_output.h framework/errors.h framework/input_subset.h
  framework/interrupt.h framework/library_entry.h framework/multipliers.h
  framework/named_registry.h framework/nlp.h framework/phase.h framework/problem.h
  framework/problem_file.h framework/problem_registry.h framework/propagate.h
  framework/second_order_jet.h framework/setting_domain.h framework/settings.h
  framework/smooth_function.h framework/trajectory.h
  transcriptions/transcription.h transcriptions/transcription_registry.h
  solvers/solver.h solvers/solver_registry.h solvers/presolve_registry.h
  driver/solve.h driver/refine.h driver/solution_io.h driver/output_folder.h
  apps/cli.h
  problems/lunar_transfer/lunar_model.h)
foreach(header ${LOBATTO_PUBLIC_HEADERS})
  get_filename_component(_lobatto_dir ${header} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/${header} DESTINATION include/lobatto/${_lobatto_dir})
endforeach()
unset(_lobatto_dir)
# Compatibility: the old paths, which forward to the new ones (docs/architecture.md, "Migration").
# They live in compat/ so that framework/ itself never includes a layer above it, and install
# into include/lobatto/framework/ beside the model's headers, where code written against them looks.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/compat/framework/ DESTINATION include/lobatto/framework
        FILES_MATCHING PATTERN "*.h")

install(EXPORT lobattoTargets NAMESPACE lobatto:: FILE lobattoTargets.cmake
        DESTINATION ${LOBATTO_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/lobattoConfig.cmake.in
  ${PROJECT_BINARY_DIR}/lobattoConfig.cmake
  INSTALL_DESTINATION ${LOBATTO_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lobattoConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/lobattoConfig.cmake ${PROJECT_BINARY_DIR}/lobattoConfigVersion.cmake
        DESTINATION ${LOBATTO_INSTALL_CMAKEDIR})

# Examples a user can copy and build against the prefix (docs/multi-phase.md, docs/tutorial.md):
#   PREFIX/share/lobatto/examples/double_integrator/, burn_coast_burn/ (each its own CMake project),
#   PREFIX/share/lobatto/examples/problems/: the sources of the built-in problems, for reading,
#   PREFIX/share/lobatto/examples/python/: the Python examples and their problem files.
set(LOBATTO_INSTALL_EXAMPLESDIR "${CMAKE_INSTALL_DATADIR}/lobatto/examples")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/examples/ DESTINATION ${LOBATTO_INSTALL_EXAMPLESDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/problems/ DESTINATION ${LOBATTO_INSTALL_EXAMPLESDIR}/problems
        FILES_MATCHING PATTERN "*.cpp" PATTERN "*.h")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/examples/ DESTINATION ${LOBATTO_INSTALL_EXAMPLESDIR}/python
        FILES_MATCHING PATTERN "*.py" PATTERN "*.json")
