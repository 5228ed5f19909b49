#!/usr/bin/env bash
# Builds and runs tests/consumer against tristereo. Usage:
#   run.sh install   SOURCE_DIR BUILD_DIR WORK_DIR   (cmake --install BUILD_DIR, then find_package)
#   run.sh subdirectory SOURCE_DIR BUILD_DIR WORK_DIR (add_subdirectory SOURCE_DIR)
# then optionally BUILD_TYPE (default Release) and FLAGS, extra compile options for the consumer
# in one argument, e.g. run.sh subdirectory SRC BUILD WORK Debug "-O0 -g -march=native".
set -eu
mode=$1 src=$2 build=$3 work=$4 type=${5:-Release} flags=${6:-}
flags=$(echo $flags | tr ' ' ';')  # a CMake list
rm -rf "$work" && mkdir -p "$work"
if [ "$mode" = install ]; then
  cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
  test -f "$work/prefix/share/cmake/tristereo/tristereoConfig.cmake"
  test -f "$work/prefix/include/tristereo/tristereo.hpp"
  cmake -S "$src/tests/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE="$type" -DCONSUMER_FLAGS="$flags" >"$work/configure.log"
else
  cmake -S "$src/tests/consumer" -B "$work/build" -DTRISTEREO_SOURCE="$src" -DCMAKE_BUILD_TYPE="$type" -DCONSUMER_FLAGS="$flags" >"$work/configure.log"
fi
cmake --build "$work/build" -j 2 >"$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/build/consumer"
