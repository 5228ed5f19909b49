# Cross-compiling for 64-bit ARM (NEON) with Debian's g++-aarch64-linux-gnu; tests run under
# qemu-user. Used by `make check-aarch64`:
#   cmake -S . -B build-aarch64 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake
# Packages: g++-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user.
#
# Libraries come from the cross sysroot (/usr/aarch64-linux-gnu). The dependencies tristereo
# needs are header-only (xsimd, Eigen, Catch2, stb), so the host's headers and CMake package
# files serve the target too; nothing of the host is linked. Debian's cross compiler searches the
# host's /usr/include after its own (so glibc's headers are the target's), and CMake never adds
# /usr/include itself (an implicit folder), so no host system header comes first.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(TRISTEREO_AARCH64_PREFIX aarch64-linux-gnu CACHE STRING "prefix of the cross tools")
set(CMAKE_C_COMPILER ${TRISTEREO_AARCH64_PREFIX}-gcc)
set(CMAKE_CXX_COMPILER ${TRISTEREO_AARCH64_PREFIX}-g++)

# Programs (ctest's add_test executables, try_run) run through qemu with the cross sysroot.
find_program(TRISTEREO_QEMU_AARCH64 NAMES qemu-aarch64 qemu-aarch64-static)
if(TRISTEREO_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR "${TRISTEREO_QEMU_AARCH64};-L;/usr/${TRISTEREO_AARCH64_PREFIX}")
endif()

# Target libraries only from the sysroot; headers and package files also from the host.
set(CMAKE_FIND_ROOT_PATH /usr/${TRISTEREO_AARCH64_PREFIX} /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# xsimd's package file sits in the host's multiarch folder (its content is arch-independent).
file(GLOB _tristereo_xsimd_dirs /usr/lib/*-linux-gnu/cmake/xsimd /usr/share/cmake/xsimd /usr/lib/cmake/xsimd)
if(_tristereo_xsimd_dirs AND NOT xsimd_DIR)
  list(GET _tristereo_xsimd_dirs 0 _tristereo_xsimd_dir)
  set(xsimd_DIR "${_tristereo_xsimd_dir}" CACHE PATH "xsimd package folder (header-only)")
endif()
