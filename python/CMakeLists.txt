# The Python package: python/lobatto/*.py and the extension _lobatto (extension.cpp), assembled in
# BUILD/python/lobatto so that PYTHONPATH=BUILD/python imports it, and installed under
# LOBATTO_PYTHON_INSTALL_DIR (where Debian's python3 looks for a prefix's packages).
# Debian's python3, for which python3-numpy and python3-pytest are installed (not another one first
# on PATH, such as a pyenv shim).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(WARNING "python3-dev or pybind11-dev missing: the Python package is not built (scripts/install-deps.sh installs them)")
  return()
endif()

set(LOBATTO_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/lobatto)
# NO_EXTRAS: no link-time optimisation (a minute of linking for a thin layer of glue).
pybind11_add_module(lobatto_python NO_EXTRAS extension.cpp)
set_target_properties(lobatto_python PROPERTIES
  OUTPUT_NAME _lobatto
  LIBRARY_OUTPUT_DIRECTORY ${LOBATTO_PYTHON_PACKAGE_DIR})
target_include_directories(lobatto_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lobatto_python PRIVATE lobatto)

file(GLOB LOBATTO_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lobatto/*.py)
add_custom_target(lobatto_python_sources ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${LOBATTO_PYTHON_PACKAGE_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${LOBATTO_PYTHON_SOURCES} ${LOBATTO_PYTHON_PACKAGE_DIR}
  DEPENDS ${LOBATTO_PYTHON_SOURCES}
  COMMENT "Python package in ${LOBATTO_PYTHON_PACKAGE_DIR}")
add_dependencies(lobatto_python lobatto_python_sources)

set(LOBATTO_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages" CACHE STRING
    "where the package 'lobatto' is installed, relative to the prefix")
file(RELATIVE_PATH _lobatto_py_to_lib "/${LOBATTO_PYTHON_INSTALL_DIR}/lobatto" "/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(lobatto_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_lobatto_py_to_lib}")
unset(_lobatto_py_to_lib)
install(TARGETS lobatto_python LIBRARY DESTINATION ${LOBATTO_PYTHON_INSTALL_DIR}/lobatto)
install(FILES ${LOBATTO_PYTHON_SOURCES} DESTINATION ${LOBATTO_PYTHON_INSTALL_DIR}/lobatto)

if(BUILD_TESTING)
  add_test(NAME python
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LOBATTO_CLI=$<TARGET_FILE:lobatto_cli>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300)
endif()
