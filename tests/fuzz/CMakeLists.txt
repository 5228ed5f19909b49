# libFuzzer harnesses (issue 9), built with clang: `make fuzz` configures this folder on its own
#   cmake -S tests/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14
# and runs each harness for FUZZ_SECONDS. The ordinary builds replay the same harnesses over the
# seed corpus (corpus/<harness>/) and every crash found (regressions/<harness>/) without libFuzzer:
# tests/hardening.cmake, the fuzz_replay_* tests.
cmake_minimum_required(VERSION 3.16)
project(tristereo_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz harnesses need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# -O1 for fuzzing campaigns; CI's smoke run builds at -O0 (make fuzz FUZZ_OPT=-O0), where the
# pipeline harnesses build five times faster (66 s against 335 s for fuzz_binocular) and run
# about five times fewer inputs a second
set(TRISTEREO_FUZZ_OPTIMIZATION "-O1" CACHE STRING "Optimization of the fuzz harnesses")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "${TRISTEREO_FUZZ_OPTIMIZATION} -gline-tables-only" CACHE STRING "fuzz build flags" FORCE)
option(TRISTEREO_FUZZ_NATIVE "Compile the harnesses for this machine (-march=native)" ON)

get_filename_component(TRISTEREO_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
add_subdirectory("${TRISTEREO_ROOT}" tristereo)  # the library target only (not the top level: no tests)
find_path(STB_INCLUDE_DIR stb/stb_image.h REQUIRED)

set(TRISTEREO_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
set(TRISTEREO_FUZZ_WARNINGS -Wall -Wextra -Wshadow -Werror)

function(tristereo_fuzz_harness name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  add_executable(${name} ${name}.cpp ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE tristereo::tristereo)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE ${TRISTEREO_FUZZ_FLAGS} ${TRISTEREO_FUZZ_WARNINGS})
  if(TRISTEREO_FUZZ_NATIVE)
    target_compile_options(${name} PRIVATE -march=native)
  endif()
  target_link_options(${name} PRIVATE ${TRISTEREO_FUZZ_FLAGS})
endfunction()

tristereo_fuzz_harness(fuzz_binocular)
tristereo_fuzz_harness(fuzz_trinocular)
tristereo_fuzz_harness(fuzz_polarized)
tristereo_fuzz_harness(fuzz_pfm)
tristereo_fuzz_harness(fuzz_pgm)
# the tool's reader, compiled from its source (stb's implementation is in it)
tristereo_fuzz_harness(fuzz_image SOURCES "${TRISTEREO_ROOT}/examples/tool/image_io.cpp")
target_include_directories(fuzz_image PRIVATE "${TRISTEREO_ROOT}/examples/tool" SYSTEM PRIVATE "${STB_INCLUDE_DIR}")
# stb 2.27 calls memcpy(NULL, p, 0) for an empty first IDAT chunk of a PNG (a legal file):
# formally undefined, harmless with every libc; the nonnull check is off for the file holding stb.
set_source_files_properties("${TRISTEREO_ROOT}/examples/tool/image_io.cpp" PROPERTIES
  COMPILE_OPTIONS "-Wno-missing-field-initializers;-Wno-shadow;-Wno-unused-function;-fno-sanitize=nonnull-attribute")
