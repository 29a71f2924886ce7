# Every dependency is a Debian package; a missing one stops configuration with its name.
# scripts/install-deps.sh installs them all.
macro(lobatto_require package debian)
  find_package(${package} ${ARGN} QUIET)
  if(NOT ${package}_FOUND)
    message(FATAL_ERROR "${package} not found: install the Debian package ${debian} "
                        "(or run scripts/install-deps.sh)")
  endif()
endmacro()

lobatto_require(Eigen3 libeigen3-dev 3.3 CONFIG)
# The system's BLAS and LAPACK (libblas.so.3, liblapack.so.3: whichever Debian's alternatives
# choose), not ATLAS's own libf77blas and libatlas. Those, as direct dependencies of liblobatto
# (through Ceres and SuiteSparse), came before libblas.so.3 in the symbol lookup, so MUMPS ran on
# ATLAS whatever BLAS the system had (docs/solvers.md, "The BLAS"). Ceres's code needs only the
# LAPACK and BLAS routines that liblapack.so and libblas.so provide.
set(BLA_VENDOR Generic)
lobatto_require(Ceres libceres-dev CONFIG)
get_target_property(LOBATTO_CERES_LIBS Ceres::ceres INTERFACE_LINK_LIBRARIES)
list(FILTER LOBATTO_CERES_LIBS EXCLUDE REGEX "libf77blas|libatlas")
set_target_properties(Ceres::ceres PROPERTIES INTERFACE_LINK_LIBRARIES "${LOBATTO_CERES_LIBS}")
lobatto_require(nlohmann_json nlohmann-json3-dev CONFIG)
lobatto_require(Boost libboost-dev 1.74 CONFIG)
lobatto_require(NLopt libnlopt-cxx-dev CONFIG)
find_package(Threads REQUIRED)  # parallel per-point evaluations (framework/parallel_for.h)

find_package(PkgConfig QUIET)
if(NOT PkgConfig_FOUND)
  message(FATAL_ERROR "pkg-config not found: install the Debian package pkg-config")
endif()
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
if(NOT IPOPT_FOUND)
  message(FATAL_ERROR "Ipopt not found by pkg-config: install the Debian package coinor-libipopt-dev")
endif()

if(BUILD_TESTING OR NOT DEFINED BUILD_TESTING)
  find_package(GTest CONFIG QUIET)
  if(NOT GTest_FOUND)
    message(FATAL_ERROR "GoogleTest not found: install the Debian package libgtest-dev")
  endif()
endif()

# MPI is optional: `mpirun lobatto sweep` (docs/sweeps.md). On by default when found (Debian:
# libopenmpi-dev, openmpi-bin); -DLOBATTO_WITH_MPI=OFF builds without it even then.
find_package(MPI QUIET COMPONENTS CXX)
option(LOBATTO_WITH_MPI "MPI support for lobatto sweep (found: ${MPI_CXX_FOUND})" ${MPI_CXX_FOUND})
if(LOBATTO_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "LOBATTO_WITH_MPI is ON but MPI was not found: install the Debian packages "
                      "libopenmpi-dev openmpi-bin, or configure with -DLOBATTO_WITH_MPI=OFF")
endif()
message(STATUS "lobatto: MPI support for sweep ${LOBATTO_WITH_MPI}")
