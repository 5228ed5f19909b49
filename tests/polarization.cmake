# Polarization stages (DESIGN.md step 8); included from tests/CMakeLists.txt.
# Demosaicing and Stokes on every arch against the scalar reference; specular regions and the
# plane fill (scalar code) once.
tristereo_add_arch_test(polarization SOURCES polarization_test.cpp)
tristereo_add_test(specular_regions_test SOURCES specular_regions_test.cpp)
tristereo_add_test(plane_fill_test SOURCES plane_fill_test.cpp)
