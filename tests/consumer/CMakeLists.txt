# A project that uses tristereo the way users do: find_package on the installed package, or
# add_subdirectory on a source tree. Built by tests/consumer/run.sh under ctest.
cmake_minimum_required(VERSION 3.16)
project(tristereo_consumer LANGUAGES CXX)

set(TRISTEREO_SOURCE "" CACHE PATH "tristereo source tree for add_subdirectory (empty: find_package)")
# e.g. "-O0;-g;-march=native": a Debug build for one arch (tests/CMakeLists.txt's consumer_debug.*)
set(CONSUMER_FLAGS "" CACHE STRING "extra compile options for the consumer (a ;-list)")
if(TRISTEREO_SOURCE)
  add_subdirectory("${TRISTEREO_SOURCE}" tristereo)
else()
  find_package(tristereo 0.1 CONFIG REQUIRED)
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tristereo::tristereo)
# firmware flags: the library must not need exceptions or RTTI
target_compile_options(consumer PRIVATE -Wall -Wextra -Werror -fno-exceptions -fno-rtti ${CONSUMER_FLAGS})
