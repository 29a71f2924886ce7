# An out-of-tree problem built against an installed lobatto:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/lobatto/prefix && cmake --build build
cmake_minimum_required(VERSION 3.25)
# A problem's derivatives are templates compiled into it, and unoptimised they run several times
# slower: without a build type asked for, this one is Release.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "The build type (Debug, Release, RelWithDebInfo)" FORCE)
endif()
project(burn_coast_burn LANGUAGES CXX)

find_package(lobatto CONFIG REQUIRED)  # the target lobatto::lobatto, C++20, its dependencies

# The problem's source goes into the executable itself: its registration runs when the program
# starts. (Put into a static library, the unreferenced object file would be dropped.)
add_executable(burn_coast_burn main.cpp burn_coast_burn.cpp)
target_link_libraries(burn_coast_burn PRIVATE lobatto::lobatto)
