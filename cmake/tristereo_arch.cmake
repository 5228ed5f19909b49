# Per-arch compiler flags, CPU detection, and per-arch translation units for runtime dispatch.
#
#   tristereo_arch_flags(<arch> <out-var>)    flags that enable xsimd's <arch>
#   tristereo_cpu_supports(<arch> <out-var>)  whether the configuring machine can run <arch>
#   tristereo_add_arch_objects(<target> ARCHS <arch>... SOURCES <file>...)
#       compiles every source once per arch (with -DTRISTEREO_ARCH=xsimd::<arch>,
#       -DTRISTEREO_ARCH_NAME=<arch> and -DTRISTEREO_ARCH_NAMESPACE=arch_<arch>, which puts the
#       library into an inline namespace of its own there, see core/config.hpp) into <target>,
#       an OBJECT library to link into a program that picks the arch at run time (xsimd::dispatch).
#       Across such a translation unit's boundary pass only plain types (pointers, ints): its
#       tristereo types are its own.
#
# Arches: sse2 (the x86-64 baseline: every tristereo operation through its generic fallback),
# sse4_2, avx2, avx512bw, avx512_icelake (avx512bw plus VPOPCNTDQ, BITALG and VBMI), neon64.
include_guard(GLOBAL)

function(tristereo_arch_flags arch out)
  if(arch STREQUAL "sse2")
    set(f -msse2)
  elseif(arch STREQUAL "sse4_2")
    set(f -msse4.2 -mpopcnt)
  elseif(arch STREQUAL "avx2")
    set(f -mavx2 -mfma -mbmi -mbmi2 -mpopcnt)
  elseif(arch STREQUAL "avx512bw")
    set(f -mavx512f -mavx512cd -mavx512dq -mavx512bw -mavx512vl -mavx2 -mfma -mbmi -mbmi2 -mpopcnt)
  elseif(arch STREQUAL "avx512_icelake")
    set(f -mavx512f -mavx512cd -mavx512dq -mavx512bw -mavx512vl -mavx512vpopcntdq -mavx512bitalg -mavx512vbmi -mavx2
          -mfma -mbmi -mbmi2 -mpopcnt)
  elseif(arch STREQUAL "neon64")
    set(f "")
  else()
    message(FATAL_ERROR "tristereo: unknown arch '${arch}'")
  endif()
  set(${out} ${f} PARENT_SCOPE)
endfunction()

# The xsimd arch type an arch name compiles to.
function(tristereo_arch_type arch out)
  if(arch STREQUAL "avx512_icelake")
    set(${out} "xsimd::avx512bw" PARENT_SCOPE)
  else()
    set(${out} "xsimd::${arch}" PARENT_SCOPE)
  endif()
endfunction()

function(tristereo_cpu_supports arch out)
  if(DEFINED TRISTEREO_CPU_${arch})
    set(${out} ${TRISTEREO_CPU_${arch}} PARENT_SCOPE)
    return()
  endif()
  if(CMAKE_CROSSCOMPILING OR NOT CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
    set(result OFF)
    if(arch STREQUAL "neon64" AND CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
      set(result ON)
    endif()
  else()
    if(arch STREQUAL "sse2")
      set(features "\"sse2\"")
    elseif(arch STREQUAL "sse4_2")
      set(features "\"sse4.2\"")
    elseif(arch STREQUAL "avx2")
      set(features "\"avx2\",\"fma\",\"bmi2\"")
    elseif(arch STREQUAL "avx512bw")
      set(features "\"avx512f\",\"avx512cd\",\"avx512dq\",\"avx512bw\",\"avx512vl\"")
    elseif(arch STREQUAL "avx512_icelake")
      set(features "\"avx512bw\",\"avx512vl\",\"avx512vpopcntdq\",\"avx512bitalg\",\"avx512vbmi\"")
    else()
      set(features "")
    endif()
    set(src "${CMAKE_BINARY_DIR}/tristereo_cpu_${arch}.cpp")
    # __builtin_cpu_supports needs literal strings: one call per feature
    set(checks "")
    string(REPLACE "," ";" feature_list "${features}")
    foreach(feat IN LISTS feature_list)
      string(APPEND checks " && __builtin_cpu_supports(${feat})")
    endforeach()
    file(WRITE "${src}" "int main() { __builtin_cpu_init(); return (1${checks}) ? 0 : 1; }\n")
    try_run(run_result compile_result "${CMAKE_BINARY_DIR}/tristereo_cpu_${arch}" "${src}")
    if(compile_result AND run_result EQUAL 0)
      set(result ON)
    else()
      set(result OFF)
    endif()
  endif()
  set(TRISTEREO_CPU_${arch} ${result} CACHE INTERNAL "CPU supports ${arch}")
  set(${out} ${result} PARENT_SCOPE)
endfunction()

function(tristereo_add_arch_objects target)
  cmake_parse_arguments(ARG "" "" "ARCHS;SOURCES" ${ARGN})
  add_library(${target} OBJECT)
  foreach(arch IN LISTS ARG_ARCHS)
    tristereo_arch_flags(${arch} flags)
    tristereo_arch_type(${arch} type)
    foreach(src IN LISTS ARG_SOURCES)
      get_filename_component(name "${src}" NAME_WE)
      get_filename_component(abs "${src}" ABSOLUTE)
      set(copy "${CMAKE_CURRENT_BINARY_DIR}/${target}/${name}_${arch}.cpp")
      file(WRITE "${copy}.in" "#include \"${abs}\"\n")
      configure_file("${copy}.in" "${copy}" COPYONLY)
      set_source_files_properties("${copy}" PROPERTIES
        COMPILE_OPTIONS "${flags}"
        COMPILE_DEFINITIONS "TRISTEREO_ARCH=${type};TRISTEREO_ARCH_NAME=${arch};TRISTEREO_ARCH_NAMESPACE=arch_${arch}")
      target_sources(${target} PRIVATE "${copy}")
    endforeach()
  endforeach()
  target_link_libraries(${target} PUBLIC tristereo::tristereo)
endfunction()
