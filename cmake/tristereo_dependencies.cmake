# xsimd and Eigen, for the tristereo target and for consumers of the installed package.
#
# Debian 12's exported xsimd target lists `xtl` in its INTERFACE_LINK_LIBRARIES, but xtl is not
# a dependency of xsimd 8 and no xtl target exists; an empty imported target satisfies the link.
find_package(xsimd 8 CONFIG REQUIRED)
if(NOT TARGET xtl)
  add_library(xtl INTERFACE IMPORTED)
endif()
find_package(Eigen3 3.3 CONFIG REQUIRED)
