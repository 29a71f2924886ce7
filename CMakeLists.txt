cmake_minimum_required(VERSION 3.25)
project(lobatto VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

include(cmake/Dependencies.cmake)
include(cmake/Sanitizers.cmake)

add_compile_options(-Wall -Wextra -Wpedantic)
# The project's own build (make run, make test, CI) treats warnings as errors; a build of the
# package elsewhere, with another compiler's new warnings, need not.
option(LOBATTO_WERROR "Treat compiler warnings as errors" OFF)
if(LOBATTO_WERROR)
  add_compile_options(-Werror)
endif()

# The derivative types (framework/second_order_jet.h, ceres::Jet) are loops over small fixed
# arrays that the compiler vectorises with the machine's widest registers (docs/solvers.md has
# what it is worth). Turn it off for a binary that must run on another CPU.
option(LOBATTO_NATIVE "Compile for the CPU of the build machine (-march=native)" ON)
if(LOBATTO_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native LOBATTO_HAS_MARCH_NATIVE)
  if(LOBATTO_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
    # GCC 12 reports a false "may be used uninitialized" inside its own AVX-512 intrinsics
    # wherever it inlines Eigen's matrix-product packing (gemm_pack_lhs); -Wuninitialized (the
    # certain cases) stays on.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      add_compile_options(-Wno-maybe-uninitialized)
    endif()
  endif()
endif()

# One shared library: problems, transcriptions and solvers register themselves from static
# initialisers, which a shared library runs on load (a static archive would drop them). It is
# made of one object library per layer (docs/architecture.md), bottom to top: the model
# (framework/), then transcriptions/, solvers/ and problems/, each on the model alone, then the
# driver (driver/: solve, refine, solution files), then the commands (apps/, bench/). Each
# layer's target names the layers it may use; tests/tools/check_layers.py fails the tests when a file
# includes a header from a layer above its own (or a sibling's).
add_library(lobatto SHARED)
function(lobatto_layer name)
  add_library(${name} OBJECT ${ARGN})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(${name} SYSTEM PUBLIC $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_libraries(${name} PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers Threads::Threads)
  target_sources(lobatto PRIVATE $<TARGET_OBJECTS:${name}>)
endfunction()

lobatto_layer(lobatto_model
  framework/expression_tape.cpp
  framework/interrupt.cpp
  framework/named_registry.cpp
  framework/multipliers.cpp
  framework/nlp.cpp
  framework/parallel_for.cpp
  framework/phase.cpp
  framework/problem.cpp
  framework/problem_file.cpp
  framework/problem_registry.cpp
  framework/dense_output.cpp
  framework/propagate.cpp
  framework/scaling.cpp
  framework/setting_domain.cpp
  framework/settings.cpp
  framework/trajectory.cpp)
lobatto_layer(lobatto_transcriptions
  transcriptions/collocation_nlp.cpp
  transcriptions/collocation_scheme.cpp
  transcriptions/internal/collocation_assembly.cpp
  transcriptions/internal/collocation_structure.cpp
  transcriptions/internal/control_rows.cpp
  transcriptions/internal/multiplier_places.cpp
  transcriptions/internal/endpoint_blocks.cpp
  transcriptions/internal/phase_layout.cpp
  transcriptions/internal/point_evaluation.cpp
  transcriptions/internal/segment_maths.cpp
  transcriptions/local_collocation.cpp
  transcriptions/radau_scheme.cpp
  transcriptions/transcription_registry.cpp)
target_link_libraries(lobatto_transcriptions PUBLIC lobatto_model)
lobatto_layer(lobatto_solvers
  solvers/ceres_feasibility.cpp
  solvers/ceres_solver.cpp
  solvers/internal/heap_reuse.cpp
  solvers/ipopt_solver.cpp
  solvers/nlopt_solver.cpp
  solvers/presolve_registry.cpp
  solvers/solver.cpp
  solvers/solver_registry.cpp)
target_link_libraries(lobatto_solvers PUBLIC lobatto_model PRIVATE PkgConfig::IPOPT NLopt::nlopt Ceres::ceres)
# A problem is a folder under problems/ and nothing else: its sources are found here.
file(GLOB LOBATTO_PROBLEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/problems/*/*.cpp)
lobatto_layer(lobatto_problems ${LOBATTO_PROBLEM_SOURCES})
target_link_libraries(lobatto_problems PUBLIC lobatto_model)
lobatto_layer(lobatto_driver
  driver/arguments.cpp
  driver/output_folder.cpp
  driver/provenance.cpp
  driver/refine.cpp
  driver/solution_io.cpp
  driver/solve.cpp)
target_link_libraries(lobatto_driver PUBLIC lobatto_model lobatto_transcriptions lobatto_solvers)

# Provenance (driver/provenance.cpp, the only file that sees these headers, so a new commit
# recompiles one file): the version and build flags, fixed at configure time, and the git commit,
# read at every build by cmake/GitRevision.cmake, which rewrites its header only when it changes.
set(LOBATTO_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
get_directory_property(_lobatto_options COMPILE_OPTIONS)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _lobatto_type)
string(JOIN " " LOBATTO_BUILD_FLAGS ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_lobatto_type}} ${_lobatto_options})
string(REGEX REPLACE "  +" " " LOBATTO_BUILD_FLAGS "${LOBATTO_BUILD_FLAGS}")
string(STRIP "${LOBATTO_BUILD_FLAGS}" LOBATTO_BUILD_FLAGS)
string(REPLACE "\\" "\\\\" LOBATTO_BUILD_FLAGS "${LOBATTO_BUILD_FLAGS}")
string(REPLACE "\"" "\\\"" LOBATTO_BUILD_FLAGS "${LOBATTO_BUILD_FLAGS}")
configure_file(cmake/lobatto_build_info.h.in ${LOBATTO_GENERATED_DIR}/lobatto_build_info.h @ONLY)
unset(_lobatto_options)
unset(_lobatto_type)
find_program(LOBATTO_GIT_EXECUTABLE git)
add_custom_target(lobatto_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DGIT=${LOBATTO_GIT_EXECUTABLE}
          -DOUTPUT=${LOBATTO_GENERATED_DIR}/lobatto_git_revision.h -P ${PROJECT_SOURCE_DIR}/cmake/GitRevision.cmake
  BYPRODUCTS ${LOBATTO_GENERATED_DIR}/lobatto_git_revision.h
  VERBATIM)
add_dependencies(lobatto_driver lobatto_git_revision)
set_source_files_properties(driver/provenance.cpp PROPERTIES INCLUDE_DIRECTORIES ${LOBATTO_GENERATED_DIR})
lobatto_layer(lobatto_commands
  apps/cli.cpp
  apps/plot_command.cpp
  apps/plot_input.cpp
  apps/plot_histories.cpp
  apps/plot_series.cpp
  apps/gnuplot.cpp
  apps/compare_command.cpp
  apps/html_report.cpp
  apps/report_command.cpp
  apps/sweep_command.cpp
  apps/sweep_grid.cpp
  apps/sweep_ledger.cpp
  apps/sweep_local.cpp
  apps/sweep_plan.cpp
  apps/sweep_continuation.cpp
  apps/sweep_point.cpp
  apps/sweep_progress.cpp
  apps/sweep_record.cpp
  apps/sweep_report.cpp
  apps/sweep_signals.cpp
  bench/bench_command.cpp)
target_link_libraries(lobatto_commands PUBLIC lobatto_driver)

add_library(lobatto::lobatto ALIAS lobatto)
# SOVERSION: a reinstall over an older build replaces libraries by their ABI version.
set_target_properties(lobatto PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(lobatto PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/lobatto>)
# Users need Ceres only for its header-only ceres/jet.h (the AD scalar): its include path is
# public, its libraries (the ceres back end's) private.
target_link_libraries(lobatto
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers Threads::Threads
  PRIVATE PkgConfig::IPOPT NLopt::nlopt Ceres::ceres)
target_include_directories(lobatto SYSTEM PUBLIC $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
# No -ftls-model=initial-exec for the per-thread scratch of the point evaluations: python3 loads
# liblobatto.so with dlopen (the extension lobatto._lobatto), and its 16 KB of thread-locals do not
# fit the static TLS that glibc keeps for libraries loaded that way ("cannot allocate memory in
# static TLS block"). docs/solvers.md has what the model was worth.
# `mpirun lobatto sweep`: apps/sweep_mpi.cpp alone sees mpi.h and LOBATTO_WITH_MPI (an object
# library, so the MPI compile flags stay out of every other file); liblobatto.so links libmpi
# PRIVATE, like Ipopt. Without MPI the same file refuses to run under mpirun.
if(LOBATTO_WITH_MPI)
  add_library(lobatto_mpi OBJECT apps/sweep_mpi.cpp)
  set_target_properties(lobatto_mpi PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(lobatto_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(lobatto_mpi SYSTEM PRIVATE $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_libraries(lobatto_mpi PRIVATE MPI::MPI_CXX Eigen3::Eigen nlohmann_json::nlohmann_json Boost::headers)
  target_compile_definitions(lobatto_mpi PRIVATE LOBATTO_WITH_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)  # the C API only
  target_sources(lobatto PRIVATE $<TARGET_OBJECTS:lobatto_mpi>)
  target_link_libraries(lobatto PRIVATE $<LINK_ONLY:MPI::MPI_CXX>)
else()
  target_sources(lobatto_commands PRIVATE apps/sweep_mpi.cpp)
endif()

add_executable(lobatto_cli apps/main.cpp)
set_target_properties(lobatto_cli PROPERTIES OUTPUT_NAME lobatto)
target_link_libraries(lobatto_cli PRIVATE lobatto)
# The KKT structure study (docs/solvers.md): the lobatto command with the study's transcription
# variants (other Hessian patterns, separated forms, renumbered NLPs) registered too.
add_executable(lobatto_kkt_study apps/main.cpp bench/kkt_study.cpp)
set_target_properties(lobatto_kkt_study PROPERTIES OUTPUT_NAME lobatto-kkt-study)
target_link_libraries(lobatto_kkt_study PRIVATE lobatto)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
include(cmake/Install.cmake)
# The Python package (not in the sanitizer build: python3 would need the sanitizer runtime preloaded).
if(NOT LOBATTO_SANITIZE)
  add_subdirectory(python)
endif()

# The tutorial's program (docs/examples/double_integrator), also built in the tree:
# bench/python_vs_compiled.py times it against the same problem built in Python.
add_executable(lobatto_tutorial docs/examples/double_integrator/main.cpp docs/examples/double_integrator/double_integrator.cpp)
set_target_properties(lobatto_tutorial PROPERTIES OUTPUT_NAME double_integrator
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
target_link_libraries(lobatto_tutorial PRIVATE lobatto)
# docs/multi-phase.md's worked example, built the same way: build/examples/burn_coast_burn.
add_executable(lobatto_example_burn_coast_burn docs/examples/burn_coast_burn/main.cpp
               docs/examples/burn_coast_burn/burn_coast_burn.cpp)
set_target_properties(lobatto_example_burn_coast_burn PROPERTIES OUTPUT_NAME burn_coast_burn
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
target_link_libraries(lobatto_example_burn_coast_burn PRIVATE lobatto)
