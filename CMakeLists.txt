cmake_minimum_required(VERSION 3.25)
# C is enabled on purpose: Debian 12's VTK config (pulled in by PCL, for the
# target that links it) needs MPI::MPI_C, which it only finds when the C
# language is enabled.
project(prunebench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# What core links publicly, and so every layer; each other package is found
# in the folder of the target that links it.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Git revision baked into the binary for summary.json, refreshed on every
# build (not only at configure time): generated/git_revision.h.
set(PB_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(pb_git_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${PB_GENERATED_DIR}/git_revision.h
          -P ${CMAKE_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${PB_GENERATED_DIR}/git_revision.h
  COMMENT "Recording the git revision")

enable_testing()

# pb_add_test(NAME SOURCES... LIBS ...): one GoogleTest binary registered with CTest.
function(pb_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PB_SOURCE_DIR="${CMAKE_SOURCE_DIR}" PB_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endfunction()

add_subdirectory(core)
add_subdirectory(plants)
add_subdirectory(sim)
add_subdirectory(pipeline)
add_subdirectory(eval)
add_subdirectory(tests)
