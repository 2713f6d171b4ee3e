# GoogleTest suite and reference CLI for the header-only superquadric midway kernels.
# Builds against liggghts_src_patch/addon/kernels only, never against LIGGGHTS.
cmake_minimum_required(VERSION 3.16)
project(superquadric_midway_kernel_tests CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2")

enable_testing()
find_package(GTest REQUIRED)
include(GoogleTest)

set(ADDON_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../liggghts_src_patch/addon/kernels)

add_executable(sq_kernel_tests
  test_shape_function.cpp
  test_pair_contact.cpp
  test_wall_contact.cpp
  test_hertz_force.cpp
  test_robustness.cpp
  test_friction.cpp
  test_overlap_gradient.cpp
  test_wall_gradient.cpp
  test_fast_paths.cpp
  test_culling.cpp)
target_include_directories(sq_kernel_tests PRIVATE ${ADDON_DIR})
target_compile_options(sq_kernel_tests PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(sq_kernel_tests PRIVATE GTest::gtest_main)
gtest_discover_tests(sq_kernel_tests)

# Reads pairs as CSV on stdin, writes kernel results as CSV (used by tests/python/test_kernels_reference.py).
add_executable(sq_contact_cli sq_contact_cli.cpp)
target_include_directories(sq_contact_cli PRIVATE ${ADDON_DIR})
target_compile_options(sq_contact_cli PRIVATE -Wall -Wextra -Wpedantic)
