# Tests of the synthetic scene renderer (examples/tool/render); included from tests/CMakeLists.txt
# when TRISTEREO_WITH_RENDER is ON.
tristereo_add_test(render_test SOURCES render_test.cpp LIBS tristereo_tool_support OPTIMIZATION -Og)
