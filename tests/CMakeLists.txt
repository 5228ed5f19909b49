find_package(Catch2 2 REQUIRED)
include(Catch)

# One Catch main for every test program (it is slow to compile).
add_library(tristereo_catch_main STATIC main.cpp)
target_link_libraries(tristereo_catch_main PUBLIC Catch2::Catch2)

# Test programs build at -O2 in Release, whose own flags are -O3 (kept for the tool and the
# benchmarks): they prove the same bits at either level, and at -O3 most of their build time
# went to vectorizing the scalar references. TRISTEREO_TEST_OPTIMIZATION= (empty) builds them
# with the build type's flags.
set(TRISTEREO_TEST_OPTIMIZATION "-O2" CACHE STRING "Optimization of the test programs in Release builds")
set(TRISTEREO_TEST_OPTIONS "$<$<CONFIG:Release>:${TRISTEREO_TEST_OPTIMIZATION}>")
# Programs that check behaviour rather than computed bits (statuses and invariants over the fuzz
# corpus, allocations, the firmware build, the regressions) build at -O0 in Release, and those
# that check whole scenes against bounds (the pipeline's contract, accuracy) at -Og: optimized,
# theirs were among the slowest builds of the suite, and they run in a second or two either way.
# The Catch main at -O0 too (it only runs them).
target_compile_options(tristereo_catch_main PRIVATE "$<$<CONFIG:Release>:-O0>")

# tristereo_add_test(<name> SOURCES ... [LIBS ...] [OPTIONS ...] [OPTIMIZATION <flag>]): a test
# program and its ctest entry; OPTIMIZATION: its level in Release (TRISTEREO_TEST_OPTIMIZATION).
function(tristereo_add_test name)
  cmake_parse_arguments(ARG "" "OPTIMIZATION" "SOURCES;LIBS;OPTIONS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE tristereo_catch_main tristereo::tristereo ${ARG_LIBS})
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  if(NOT DEFINED ARG_OPTIMIZATION)
    set(ARG_OPTIMIZATION ${TRISTEREO_TEST_OPTIMIZATION})
  elseif(ARG_OPTIMIZATION STREQUAL "-Og")
    # GCC 12 warns falsely of uninitialized values in its own AVX-512 headers at -Og
    list(APPEND ARG_OPTIMIZATION -Wno-maybe-uninitialized)
  endif()
  target_compile_options(${name} PRIVATE ${TRISTEREO_WARNINGS} ${ARG_OPTIONS} "$<$<CONFIG:Release>:${ARG_OPTIMIZATION}>")
  target_compile_definitions(${name} PRIVATE TRISTEREO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# Synthetic scenes (the renderer's own tests live in render.cmake).
if(TRISTEREO_WITH_RENDER)
  include("${CMAKE_CURRENT_SOURCE_DIR}/render.cmake")
endif()

# The arches of the per-arch tests (the stage kernels against their scalar references, ...):
# every arch the library has for this processor, unless the cache variable names fewer.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set(tristereo_all_test_archs sse2 sse4_2 avx2 avx512bw avx512_icelake)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
  set(tristereo_all_test_archs neon64)
endif()
set(TRISTEREO_TEST_ARCHS "${tristereo_all_test_archs}" CACHE STRING "The arches of the per-arch tests")

# tristereo_add_arch_test(<name> SOURCES ...): test files run once per arch, as the ctest
# entries <name>.<arch>. For each arch, all such files build into one program,
# arch_tests_<arch>, compiled with that arch's flags and TRISTEREO_TEST_ARCH (see arch.hpp), as
# one translation unit: the files share their headers and most of their pipeline
# instantiations, which are the bulk of the build. Each entry runs its own files (Catch's file
# tags, -#). tristereo_add_arch_programs() makes the programs once every group is known.
function(tristereo_add_arch_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  set_property(GLOBAL APPEND PROPERTY TRISTEREO_ARCH_TEST_GROUPS ${name})
  set_property(GLOBAL PROPERTY TRISTEREO_ARCH_TEST_SOURCES_${name} ${ARG_SOURCES})
endfunction()

# Every arch is built on any x86-64 host, and ctest runs those this CPU can execute (the others
# are reported at configure time). TRISTEREO_TEST_ONLY_RUNNABLE_ARCHS=ON (the sanitizer build)
# leaves out the arches this CPU cannot run instead of building them.
option(TRISTEREO_TEST_ONLY_RUNNABLE_ARCHS "Build the per-arch tests only for the arches this CPU runs" OFF)
function(tristereo_add_arch_programs)
  get_property(groups GLOBAL PROPERTY TRISTEREO_ARCH_TEST_GROUPS)
  # every group's files, and the Catch test spec that selects them: [#file],[#file],...
  set(sources "")
  foreach(group IN LISTS groups)
    get_property(files GLOBAL PROPERTY TRISTEREO_ARCH_TEST_SOURCES_${group})
    list(APPEND sources ${files})
    set(spec_${group} "")
    foreach(file IN LISTS files)
      get_filename_component(stem ${file} NAME_WE)
      list(APPEND spec_${group} "[#${stem}]")
    endforeach()
    string(REPLACE ";" "," spec_${group} "${spec_${group}}")
  endforeach()
  set(coverage "")
  foreach(arch IN LISTS TRISTEREO_TEST_ARCHS)
    tristereo_cpu_supports(${arch} can_run)
    if(can_run)
      list(APPEND coverage "${arch}=run")
    elseif(NOT TRISTEREO_TEST_ONLY_RUNNABLE_ARCHS)
      list(APPEND coverage "${arch}=skip")
    endif()
    if(TRISTEREO_TEST_ONLY_RUNNABLE_ARCHS AND NOT can_run)
      message(STATUS "tristereo: this CPU cannot run ${arch}; arch_tests_${arch} is not built")
      continue()
    endif()
    tristereo_arch_flags(${arch} flags)
    tristereo_arch_type(${arch} type)
    set(program arch_tests_${arch})
    add_executable(${program} ${sources})
    set_target_properties(${program} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
    target_link_libraries(${program} PRIVATE tristereo_catch_main tristereo::tristereo)
    target_include_directories(${program} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
    target_compile_options(${program} PRIVATE ${TRISTEREO_WARNINGS} ${flags} ${TRISTEREO_TEST_OPTIONS})
    target_compile_definitions(${program} PRIVATE TRISTEREO_TEST_ARCH=${type}
                               TRISTEREO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
    if(NOT can_run)
      message(STATUS "tristereo: this CPU cannot run ${arch}; ${program} is built but not run")
      continue()
    endif()
    foreach(group IN LISTS groups)
      add_test(NAME ${group}.${arch} COMMAND ${program} "-#" "${spec_${group}}" -w NoTests)
    endforeach()
  endforeach()
  # which arches ran and which were skipped, checked against the CPU (make test prints it)
  string(REPLACE ";" " " coverage "${coverage}")
  add_executable(arch_coverage arch_coverage.cpp)
  target_compile_definitions(arch_coverage PRIVATE TRISTEREO_ARCH_COVERAGE="${coverage}")
  add_test(NAME arch_coverage COMMAND arch_coverage)
endfunction()

tristereo_add_arch_test(stages SOURCES simd_ops_test.cpp census_transform_test.cpp cost_volume_test.cpp
                        path_aggregation_test.cpp sgm_strips_test.cpp winner_takes_all_test.cpp
                        cost_upsampling_test.cpp binocular_test.cpp)

# Stages that land through their own files (each guarded so that a missing one is no error).
foreach(part polarization wires)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake")
    include("${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake")
  endif()
endforeach()

# The pipeline on analytic scenes, bad input, caller memory, threads; file helpers.
tristereo_add_test(pipeline_test SOURCES pipeline_test.cpp OPTIONS ${TRISTEREO_MACHINE_FLAGS} OPTIMIZATION -Og)
if(CMAKE_CROSSCOMPILING)  # run under an emulator (qemu-user), whose kernel calls are not the kernel's
  target_compile_definitions(pipeline_test PRIVATE TRISTEREO_TEST_EMULATED=1)
endif()
tristereo_add_test(io_test SOURCES io_test.cpp)
target_compile_definitions(io_test PRIVATE TRISTEREO_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")

# Rigs and reprojection (include/tristereo/geometry) against the pinhole model.
tristereo_add_test(geometry_test SOURCES geometry_test.cpp OPTIMIZATION -O0)

# Accuracy on the Middlebury scenes of tests/data.
tristereo_add_test(middlebury_test SOURCES middlebury_test.cpp LIBS tristereo_tool_support OPTIMIZATION -Og)

# The OpenCV adapter (include/tristereo/opencv.hpp) against the native API, where OpenCV is found
# (make test installs it); elsewhere a ctest entry says that it is skipped.
if(OpenCV_FOUND AND TARGET opencv_imgproc AND TARGET opencv_imgcodecs)
  tristereo_add_test(opencv_adapter_test SOURCES opencv_adapter_test.cpp OPTIMIZATION -Og
                     LIBS tristereo_tool_support opencv_core opencv_imgproc opencv_calib3d opencv_imgcodecs)
  target_compile_definitions(opencv_adapter_test PRIVATE TRISTEREO_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
else()
  if(TRISTEREO_WITH_OPENCV)
    set(tristereo_opencv_skip "OpenCV not found (Debian: libopencv-dev)")
  else()
    set(tristereo_opencv_skip "TRISTEREO_WITH_OPENCV is OFF")
  endif()
  message(STATUS "tristereo: ${tristereo_opencv_skip}; opencv_adapter_test is skipped")
  add_test(NAME opencv_adapter_test COMMAND sh -c "echo 'skipped: ${tristereo_opencv_skip}'; exit 77")
  set_tests_properties(opencv_adapter_test PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Every C++ file as clang-format writes it (`make format`).
find_program(TRISTEREO_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(TRISTEREO_CLANG_FORMAT)
  add_test(NAME format_check COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh" "${TRISTEREO_CLANG_FORMAT}"
           "${PROJECT_SOURCE_DIR}")
else()
  message(STATUS "tristereo: clang-format not found; the format check is left out")
endif()

# The tool on good and bad command lines and files.
add_test(NAME cli_test COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh" $<TARGET_FILE:tristereo_cli>
         "${CMAKE_CURRENT_SOURCE_DIR}/data" "${CMAKE_CURRENT_BINARY_DIR}/cli_work")

# Consumers: against the installed package (find_package) and through add_subdirectory, both
# built with -fno-exceptions -fno-rtti and running in caller memory. They are builds of their
# own with their own flags: the sanitizer and cross builds, which would repeat them as they
# are, turn them off (TRISTEREO_CONSUMER_TESTS=OFF).
option(TRISTEREO_CONSUMER_TESTS "Build and run tests/consumer as a user's project would" ON)
if(TRISTEREO_CONSUMER_TESTS)
if(TRISTEREO_INSTALL)
  add_test(NAME consumer_find_package COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh" install
           "${PROJECT_SOURCE_DIR}" "${PROJECT_BINARY_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/consumer_install")
endif()
add_test(NAME consumer_add_subdirectory COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh" subdirectory
         "${PROJECT_SOURCE_DIR}" "${PROJECT_BINARY_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/consumer_subdirectory")
# The consumer in a Debug build (-O0 -g, where GCC turns some intrinsics into macros: see
# simd/compat.hpp) for every arch this CPU runs, and for -march=native; same compiler and launcher.
set(consumer_debug_archs native)
foreach(arch IN LISTS TRISTEREO_TEST_ARCHS)
  tristereo_cpu_supports(${arch} consumer_can_run)
  if(consumer_can_run)
    list(APPEND consumer_debug_archs ${arch})
  endif()
endforeach()
set(consumer_debug_env "CXX=${CMAKE_CXX_COMPILER}")
if(CMAKE_CXX_COMPILER_LAUNCHER)
  list(APPEND consumer_debug_env "CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
endif()
foreach(arch IN LISTS consumer_debug_archs)
  if(arch STREQUAL "native")
    set(consumer_flags -march=native)
  else()
    tristereo_arch_flags(${arch} consumer_flags)
  endif()
  string(REPLACE ";" " " consumer_flags "-O0;-g;${consumer_flags}")
  add_test(NAME consumer_debug.${arch} COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh" subdirectory
           "${PROJECT_SOURCE_DIR}" "${PROJECT_BINARY_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/consumer_debug_${arch}" Debug
           "${consumer_flags}")
  set_tests_properties(consumer_debug.${arch} PROPERTIES ENVIRONMENT "${consumer_debug_env}")
endforeach()
endif()

# The trinocular kernels and pipeline, per arch.
tristereo_add_arch_test(trinocular SOURCES trinocular_test.cpp)

# The polarization-aware pipeline on a rendered window scene (needs the renderer).
if(TRISTEREO_WITH_RENDER)
  tristereo_add_test(polarized_test SOURCES polarized_test.cpp LIBS tristereo_tool_support OPTIMIZATION -Og)
endif()

# Semantic wire triangulation on analytic wires.
tristereo_add_test(wire_triangulation_test SOURCES wire_triangulation_test.cpp OPTIONS ${TRISTEREO_MACHINE_FLAGS} OPTIMIZATION -Og)

include("${CMAKE_CURRENT_SOURCE_DIR}/hardening.cmake" OPTIONAL)

tristereo_add_arch_programs()

# The tests that need nothing x86-only carry the label `portable` (make check-aarch64 builds
# their programs, the target tristereo_portable_tests, and runs them under qemu).
set(tristereo_portable_tests pipeline_test io_test geometry_test hardening_firmware hardening_allocations hardening_regressions
                             arch_coverage)
set(tristereo_portable_programs ${tristereo_portable_tests})
foreach(harness IN LISTS tristereo_fuzz_harnesses)
  string(REPLACE "fuzz_" "fuzz_replay_" replay ${harness})
  list(APPEND tristereo_portable_tests ${replay})
  list(APPEND tristereo_portable_programs ${replay})
endforeach()
get_property(tristereo_arch_groups GLOBAL PROPERTY TRISTEREO_ARCH_TEST_GROUPS)
foreach(arch IN LISTS TRISTEREO_TEST_ARCHS)
  if(TARGET arch_tests_${arch})
    list(APPEND tristereo_portable_programs arch_tests_${arch})
  endif()
  foreach(group IN LISTS tristereo_arch_groups)
    if(TEST ${group}.${arch})
      list(APPEND tristereo_portable_tests ${group}.${arch})
    endif()
  endforeach()
endforeach()
set_tests_properties(${tristereo_portable_tests} PROPERTIES LABELS portable)
add_custom_target(tristereo_portable_tests DEPENDS ${tristereo_portable_programs})

# The runtime-dispatch example picks an arch this CPU runs and gets the right answer.
if(TARGET dispatch_example)
  add_test(NAME dispatch_example COMMAND dispatch_example)
endif()

# The OpenCV adapter's example runs on a Middlebury scene and writes its colourised disparity.
if(TARGET opencv_switch)
  add_test(NAME opencv_switch_example COMMAND opencv_switch "${CMAKE_CURRENT_SOURCE_DIR}/data/middlebury/tsukuba/left.png"
           "${CMAKE_CURRENT_SOURCE_DIR}/data/middlebury/tsukuba/right.png" "${CMAKE_CURRENT_BINARY_DIR}/opencv_switch_tsukuba.png" 16)
endif()

# The speckle filter (scalar code, once) against its reference.
tristereo_add_test(speckle_filter_test SOURCES speckle_filter_test.cpp)

# The Python module (python/) under pytest: against the tool, bit for bit, and its example.
# Where the module is not built, or its interpreter lacks numpy or pytest (make test installs
# them), a ctest entry says that it is skipped.
set(tristereo_python_skip "")
get_property(tristereo_python GLOBAL PROPERTY TRISTEREO_PYTHON_EXECUTABLE)
if(NOT TARGET tristereo_python)
  set(tristereo_python_skip "the Python module is not built (pybind11-dev, python3-dev; TRISTEREO_WITH_PYTHON)")
else()
  execute_process(COMMAND "${tristereo_python}" -c "import numpy, pytest" RESULT_VARIABLE tristereo_python_missing
                  OUTPUT_QUIET ERROR_QUIET)
  if(tristereo_python_missing)
    set(tristereo_python_skip "${tristereo_python} lacks numpy or pytest (Debian: python3-numpy python3-pytest)")
  endif()
endif()
if(tristereo_python_skip STREQUAL "")
  add_test(NAME python_test COMMAND "${tristereo_python}" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/python")
  file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/python_work")
  set_tests_properties(python_test PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TRISTEREO_TOOL=$<TARGET_FILE:tristereo_cli>;TRISTEREO_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data;TRISTEREO_WORK=${CMAKE_CURRENT_BINARY_DIR}/python_work")
  # the example writes its figure (with OpenCV's panel where python3-opencv is there)
  add_test(NAME python_example COMMAND "${tristereo_python}" "${PROJECT_SOURCE_DIR}/examples/python/compare_opencv.py"
           "${CMAKE_CURRENT_SOURCE_DIR}/data/middlebury/cones" --out "${CMAKE_CURRENT_BINARY_DIR}/python_work/compare_cones.png")
  set_tests_properties(python_example PROPERTIES ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg"
                       PASS_REGULAR_EXPRESSION "tristereo: .* ms, bad-2 [0-9.]+ %")
else()
  message(STATUS "tristereo: ${tristereo_python_skip}; python_test is skipped")
  add_test(NAME python_test COMMAND sh -c "echo 'skipped: ${tristereo_python_skip}'; exit 77")
  set_tests_properties(python_test PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Everything the suite runs (make test builds this, not the benchmarks).
get_property(tristereo_test_targets DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
add_custom_target(tristereo_tests DEPENDS ${tristereo_test_targets} tristereo_cli)
foreach(example dispatch_example opencv_switch tristereo_python)
  if(TARGET ${example})
    add_dependencies(tristereo_tests ${example})
  endif()
endforeach()
