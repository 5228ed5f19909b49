# Tests of the wire stages (DESIGN.md step 7); included from tests/CMakeLists.txt.
# Per arch: Sobel, Canny, the ridge detector and the wire regions against their scalar
# references (tests/reference/wires.hpp) and on synthetic images; programs wires_<arch>.
tristereo_add_arch_test(wires SOURCES simd_float_ops_test.cpp sobel_test.cpp canny_test.cpp
                        ridge_detector_test.cpp wire_regions_test.cpp)
# Edge linking (scalar).
tristereo_add_test(wires_chains_test SOURCES wires_chains_test.cpp)
