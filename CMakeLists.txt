cmake_minimum_required(VERSION 3.16)
project(tristereo VERSION 0.1.0 DESCRIPTION "Header-only SIMD stereo matching kernels" LANGUAGES CXX)

if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(TRISTEREO_IS_TOP_LEVEL ON)
else()
  set(TRISTEREO_IS_TOP_LEVEL OFF)
endif()

option(TRISTEREO_BUILD_TESTS "Build the tests" ${TRISTEREO_IS_TOP_LEVEL})
option(TRISTEREO_BUILD_EXAMPLES "Build the tristereo tool and the examples" ${TRISTEREO_IS_TOP_LEVEL})
option(TRISTEREO_BUILD_BENCHMARKS "Build the benchmarks" ${TRISTEREO_IS_TOP_LEVEL})
option(TRISTEREO_INSTALL "Generate the install target" ${TRISTEREO_IS_TOP_LEVEL})
option(TRISTEREO_NATIVE "Compile the tool, tests and benchmarks for this machine (-march=native)" ON)
option(TRISTEREO_WITH_RENDER "Build the synthetic scene renderer into the tool (tristereo scene)" ON)
option(TRISTEREO_WITH_OPENCV "Compare against OpenCV's StereoSGBM where OpenCV is found" ON)
option(TRISTEREO_WITH_PYTHON "Build the Python module (python/) where pybind11 and Python are found" ON)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(tristereo_dependencies)  # xsimd (with the Debian xtl shim) and Eigen

add_library(tristereo INTERFACE)
add_library(tristereo::tristereo ALIAS tristereo)
target_include_directories(tristereo INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(tristereo INTERFACE cxx_std_17)
target_link_libraries(tristereo INTERFACE xsimd Eigen3::Eigen)

if(TRISTEREO_INSTALL)
  include(CMakePackageConfigHelpers)
  set(TRISTEREO_CMAKE_DIR "${CMAKE_INSTALL_DATADIR}/cmake/tristereo")
  install(TARGETS tristereo EXPORT tristereoTargets)
  install(DIRECTORY include/tristereo DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  install(EXPORT tristereoTargets NAMESPACE tristereo:: DESTINATION "${TRISTEREO_CMAKE_DIR}")
  configure_package_config_file(cmake/tristereoConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/tristereoConfig.cmake"
    INSTALL_DESTINATION "${TRISTEREO_CMAKE_DIR}")
  write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/tristereoConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/tristereoConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/tristereoConfigVersion.cmake"
    cmake/tristereo_arch.cmake DESTINATION "${TRISTEREO_CMAKE_DIR}")
  install(FILES LICENSE DESTINATION "${CMAKE_INSTALL_DATADIR}/doc/tristereo")
endif()

if(TRISTEREO_BUILD_TESTS OR TRISTEREO_BUILD_EXAMPLES OR TRISTEREO_BUILD_BENCHMARKS)
  include(tristereo_arch)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  # Everything of ours beyond the headers builds with warnings as errors.
  set(TRISTEREO_WARNINGS -Wall -Wextra -Wshadow -Werror)
  set(TRISTEREO_MACHINE_FLAGS "")
  if(TRISTEREO_NATIVE)
    set(TRISTEREO_MACHINE_FLAGS -march=native)
  endif()
  if(TRISTEREO_WITH_OPENCV)
    find_package(OpenCV QUIET COMPONENTS core imgproc calib3d)
  endif()
  add_subdirectory(examples)
  if(TRISTEREO_WITH_PYTHON AND TRISTEREO_BUILD_EXAMPLES AND NOT CMAKE_CROSSCOMPILING)
    add_subdirectory(python)
  endif()
endif()

if(TRISTEREO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(TRISTEREO_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
