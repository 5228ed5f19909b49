find_package(Catch2 2 REQUIRED)
include(Catch)

# One Catch main for every test program (it is slow to compile).
add_library(tristereo_catch_main STATIC main.cpp)
target_link_libraries(tristereo_catch_main PUBLIC Catch2::Catch2)

# tristereo_add_test(<name> SOURCES ... [LIBS ...] [OPTIONS ...]): a test program and its ctest entry.
function(tristereo_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;OPTIONS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE tristereo_catch_main tristereo::tristereo ${ARG_LIBS})
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE ${TRISTEREO_WARNINGS} ${ARG_OPTIONS})
  target_compile_definitions(${name} PRIVATE TRISTEREO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# Synthetic scenes (the renderer's own tests live in render.cmake).
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/render.cmake" AND TRISTEREO_WITH_RENDER)
  include("${CMAKE_CURRENT_SOURCE_DIR}/render.cmake")
endif()
