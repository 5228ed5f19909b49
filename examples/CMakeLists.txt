# Support code shared by the tool, the tests and the benchmarks (image files, metrics,
# scene folders, the run-time matcher choice, the OpenCV baseline).
# CLI11 parses the tool's command line and nlohmann_json writes and reads its JSON: dependencies
# of the tool and its support code only, never of the header-only library.
find_path(STB_INCLUDE_DIR stb/stb_image.h REQUIRED)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)

add_library(tristereo_tool_support STATIC
  tool/image_io.cpp tool/matcher.cpp tool/options.cpp tool/rig_io.cpp tool/scene.cpp
  tool/opencv_baseline.cpp)
# The pipelines the tool chooses among at run time: tool/pipelines.cpp once per family (census
# window and camera count), so that they compile in parallel (see tool/matcher_pipelines.hpp).
# TRISTEREO_TOOL_PIPELINE_OPTIONS: more options for them alone (the sanitizer build compiles them
# uninstrumented: library code, which the library's own tests check under the sanitizers).
set(TRISTEREO_TOOL_PIPELINE_OPTIONS "" CACHE STRING "Extra compile options of the tool's pipeline instantiations")
# TRISTEREO_TOOL_FAMILIES: all of them, or a list such as 9x7_2 (what `make demo` builds, the
# family the demo runs): the tool then refuses the others, saying how to build them.
set(TRISTEREO_TOOL_FAMILIES "all" CACHE STRING "The tool's pipeline families: all, or a list of <census>_<cameras> (e.g. 9x7_2)")
foreach(census 5x5 7x7 9x7)
  foreach(cameras 2 3)
    if(NOT TRISTEREO_TOOL_FAMILIES STREQUAL "all" AND NOT "${census}_${cameras}" IN_LIST TRISTEREO_TOOL_FAMILIES)
      set_property(SOURCE tool/matcher.cpp APPEND PROPERTY COMPILE_DEFINITIONS TRISTEREO_TOOL_HAS_${census}_${cameras}=0)
      continue()
    endif()
    set_property(SOURCE tool/matcher.cpp APPEND PROPERTY COMPILE_DEFINITIONS TRISTEREO_TOOL_HAS_${census}_${cameras}=1)
    set(family "${CMAKE_CURRENT_BINARY_DIR}/tool_pipelines/pipelines_${census}_${cameras}.cpp")
    set(polarized 0)
    if(census STREQUAL "9x7")
      set(polarized 1)  # the polarized pipeline is offered over the 9x7 census
    endif()
    string(CONCAT content "#define TRISTEREO_TOOL_CENSUS census_${census}\n#define TRISTEREO_TOOL_CAMERAS ${cameras}\n"
           "#define TRISTEREO_TOOL_POLARIZED ${polarized}\n#include \"${CMAKE_CURRENT_SOURCE_DIR}/tool/pipelines.cpp\"\n")
    file(CONFIGURE OUTPUT "${family}" CONTENT "${content}" @ONLY)
    target_sources(tristereo_tool_support PRIVATE "${family}")
    set_source_files_properties("${family}" PROPERTIES COMPILE_OPTIONS "${TRISTEREO_TOOL_PIPELINE_OPTIONS}")
  endforeach()
endforeach()
target_include_directories(tristereo_tool_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/tool" SYSTEM PRIVATE "${STB_INCLUDE_DIR}")
# nlohmann_json is public: the tests parse the JSON the tool writes with it
target_link_libraries(tristereo_tool_support PUBLIC tristereo::tristereo nlohmann_json::nlohmann_json PRIVATE CLI11::CLI11)
target_compile_options(tristereo_tool_support PRIVATE ${TRISTEREO_WARNINGS} PUBLIC ${TRISTEREO_MACHINE_FLAGS})
set_source_files_properties(tool/image_io.cpp PROPERTIES COMPILE_OPTIONS "-Wno-missing-field-initializers;-Wno-shadow;-Wno-unused-function")
if(OpenCV_FOUND)
  target_compile_definitions(tristereo_tool_support PUBLIC TRISTEREO_WITH_OPENCV=1)
  target_link_libraries(tristereo_tool_support PRIVATE ${OpenCV_LIBS})
  target_include_directories(tristereo_tool_support SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  message(STATUS "tristereo: comparing against OpenCV ${OpenCV_VERSION}")
else()
  message(STATUS "tristereo: OpenCV not found, comparisons against StereoSGBM are left out")
endif()

# The synthetic scene renderer (`tristereo scene`).
if(TRISTEREO_WITH_RENDER)
  include("${CMAKE_CURRENT_SOURCE_DIR}/render.cmake")
  target_compile_definitions(tristereo_tool_support PUBLIC TRISTEREO_WITH_RENDER=1)
endif()

add_executable(tristereo_cli tool/main.cpp)
set_target_properties(tristereo_cli PROPERTIES OUTPUT_NAME tristereo)
target_link_libraries(tristereo_cli PRIVATE tristereo_tool_support)
target_compile_options(tristereo_cli PRIVATE ${TRISTEREO_WARNINGS})
# `tristereo demo` runs on the source tree's cones when it is there, else on the installed copy
# (with scenes.tsv one folder up: it gives the scene's number of disparities).
target_compile_definitions(tristereo_cli PRIVATE
  TRISTEREO_DEMO_SCENE="${PROJECT_SOURCE_DIR}/tests/data/middlebury/cones"
  TRISTEREO_DEMO_SCENE_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/tristereo/demo/cones")
if(TRISTEREO_INSTALL)
  install(TARGETS tristereo_cli RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/tests/data/middlebury/cones/"
          DESTINATION "${CMAKE_INSTALL_DATADIR}/tristereo/demo/cones")
  install(FILES "${PROJECT_SOURCE_DIR}/tests/data/middlebury/scenes.tsv" DESTINATION "${CMAKE_INSTALL_DATADIR}/tristereo/demo")
endif()

# Runtime dispatch: the matcher compiled once per arch, picked at run time by xsimd::dispatch in
# a program built for the x86-64 baseline (no -march=native here).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  tristereo_add_arch_objects(tristereo_dispatch_arch ARCHS sse2 sse4_2 avx2 avx512bw SOURCES dispatch/match_arch.cpp)
  target_compile_options(tristereo_dispatch_arch PRIVATE ${TRISTEREO_WARNINGS})
  add_executable(dispatch_example dispatch/main.cpp)
  target_link_libraries(dispatch_example PRIVATE tristereo_dispatch_arch tristereo::tristereo)
  target_compile_options(dispatch_example PRIVATE ${TRISTEREO_WARNINGS})
endif()

# The OpenCV adapter (include/tristereo/opencv.hpp): a StereoSGBM program switched to tristereo
# by one line. Only where OpenCV is found; the library never needs it.
if(OpenCV_FOUND AND TARGET opencv_imgproc AND TARGET opencv_imgcodecs)
  add_executable(opencv_switch opencv_switch.cpp)
  target_link_libraries(opencv_switch PRIVATE tristereo::tristereo opencv_core opencv_imgproc opencv_calib3d
                        opencv_imgcodecs)
  target_compile_options(opencv_switch PRIVATE ${TRISTEREO_WARNINGS} ${TRISTEREO_MACHINE_FLAGS})
endif()
