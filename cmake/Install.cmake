# `cmake --install build --prefix PREFIX` installs
#   PREFIX/include/lobatto/{framework,transcriptions,solvers}/*.h, apps/cli.h and
#     problems/lunar_transfer/lunar_model.h (relative paths kept: #include "framework/registry.h"),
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

# Headers: every *.h of these folders (globbed at install time, so new ones are picked up).
foreach(dir framework transcriptions solvers)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION include/lobatto/${dir}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/apps/cli.h DESTINATION include/lobatto/apps)
install(FILES ${PROJECT_SOURCE_DIR}/problems/lunar_transfer/lunar_model.h
        DESTINATION include/lobatto/problems/lunar_transfer)

install(EXPORT lobattoTargets NAMESPACE lobatto:: FILE lobattoTargets.cmake
        DESTINATION ${LOBATTO_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/lobattoConfig.cmake.in
  ${PROJECT_BINARY_DIR}/lobattoConfig.cmake
  INSTALL_DESTINATION ${LOBATTO_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lobattoConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/lobattoConfig.cmake ${PROJECT_BINARY_DIR}/lobattoConfigVersion.cmake
        DESTINATION ${LOBATTO_INSTALL_CMAKEDIR})
