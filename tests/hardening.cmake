# Hardening tests (issue 9); included at the end of tests/CMakeLists.txt.
#   hardening_firmware          the umbrella header and every pipeline built with -fno-exceptions
#                               -fno-rtti, run in static memory
#   hardening_allocations       compute() makes no heap allocation after construction (a counting
#                               global operator new), serial and on a thread_pool
#   hardening_regressions       one test case per library bug the hardening found
#   hardening_overflow.<arch>   worst-case costs through the 3-level pipeline against the 32-bit
#                               scalar references
#   hardening_checksum.<arch>   disparities of a fixed analytic scene, hashed, equal to the x86
#                               values on every arch (NEON included)
#   fuzz_replay_<harness>       the fuzz harnesses of tests/fuzz over their seed corpus and every
#                               crash input kept as a regression (tests/fuzz/regressions/<harness>)

set(TRISTEREO_FUZZ_DIR "${CMAKE_CURRENT_SOURCE_DIR}/fuzz")

add_executable(hardening_firmware hardening_firmware.cpp)
target_link_libraries(hardening_firmware PRIVATE tristereo::tristereo)
target_compile_options(hardening_firmware PRIVATE ${TRISTEREO_WARNINGS} ${TRISTEREO_MACHINE_FLAGS} -fno-exceptions -fno-rtti
                       "$<$<CONFIG:Release>:-O0>")
add_test(NAME hardening_firmware COMMAND hardening_firmware)

tristereo_add_test(hardening_allocations SOURCES hardening_allocations_test.cpp OPTIONS ${TRISTEREO_MACHINE_FLAGS} OPTIMIZATION -O0)
tristereo_add_test(hardening_regressions SOURCES hardening_regressions_test.cpp OPTIONS ${TRISTEREO_MACHINE_FLAGS} OPTIMIZATION -O0)
tristereo_add_arch_test(hardening_overflow SOURCES hardening_overflow_test.cpp)
tristereo_add_arch_test(hardening_checksum SOURCES hardening_checksum_test.cpp)

# Replays: the harness sources with a main of their own instead of libFuzzer (any compiler).
# They check statuses and invariants over a corpus, not speed: unoptimized in Release (the
# pipeline harnesses, every census x paths x levels, took 75-92 s each to build at -O1, 24 s at
# -O0, and replay their corpus in 0.4 s).
# The sanitizer build leaves them out (TRISTEREO_FUZZ_REPLAYS=OFF): in CI, `make fuzz` runs the
# same seeds and regressions first, under AddressSanitizer and UndefinedBehaviorSanitizer.
option(TRISTEREO_FUZZ_REPLAYS "Replay the fuzz corpus and regressions in ctest" ON)
find_path(TRISTEREO_STB_INCLUDE_DIR stb/stb_image.h)
set(tristereo_fuzz_harnesses "")
if(TRISTEREO_FUZZ_REPLAYS)
  set(tristereo_fuzz_harnesses fuzz_binocular fuzz_trinocular fuzz_polarized fuzz_pfm fuzz_pgm)
  if(TRISTEREO_STB_INCLUDE_DIR)
    list(APPEND tristereo_fuzz_harnesses fuzz_image)
  endif()
endif()
foreach(harness IN LISTS tristereo_fuzz_harnesses)
  string(REPLACE "fuzz_" "fuzz_replay_" replay ${harness})
  add_executable(${replay} "${TRISTEREO_FUZZ_DIR}/${harness}.cpp" "${TRISTEREO_FUZZ_DIR}/replay_main.cpp")
  target_link_libraries(${replay} PRIVATE tristereo::tristereo)
  target_include_directories(${replay} PRIVATE "${TRISTEREO_FUZZ_DIR}")
  target_compile_options(${replay} PRIVATE ${TRISTEREO_WARNINGS} ${TRISTEREO_MACHINE_FLAGS} "$<$<CONFIG:Release>:-O0>")
  add_test(NAME ${replay} COMMAND ${replay} "${TRISTEREO_FUZZ_DIR}/corpus/${harness}" "${TRISTEREO_FUZZ_DIR}/regressions/${harness}")
endforeach()
if(TARGET fuzz_replay_image)
  # the tool's image reader, from its source (it holds stb's implementation)
  set(tristereo_image_io "${PROJECT_SOURCE_DIR}/examples/tool/image_io.cpp")
  target_sources(fuzz_replay_image PRIVATE "${tristereo_image_io}")
  target_include_directories(fuzz_replay_image PRIVATE "${PROJECT_SOURCE_DIR}/examples/tool" SYSTEM PRIVATE "${TRISTEREO_STB_INCLUDE_DIR}")
  # (the nonnull check: see tests/fuzz/CMakeLists.txt; a no-op without -fsanitize)
  set_source_files_properties("${tristereo_image_io}" PROPERTIES
    COMPILE_OPTIONS "-Wno-missing-field-initializers;-Wno-shadow;-Wno-unused-function;-fno-sanitize=nonnull-attribute")
endif()
