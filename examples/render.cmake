# The synthetic scene renderer behind `tristereo scene` (issue 4): tool code, not part of the
# header-only library. Included from examples/CMakeLists.txt when TRISTEREO_WITH_RENDER is ON.
target_sources(tristereo_tool_support PRIVATE
  "${CMAKE_CURRENT_LIST_DIR}/tool/scene_command.cpp"
  "${CMAKE_CURRENT_LIST_DIR}/tool/render/builder.cpp"
  "${CMAKE_CURRENT_LIST_DIR}/tool/render/presets.cpp"
  "${CMAKE_CURRENT_LIST_DIR}/tool/render/renderer.cpp"
  "${CMAKE_CURRENT_LIST_DIR}/tool/render/scene_folder.cpp"
  "${CMAKE_CURRENT_LIST_DIR}/tool/render/shading.cpp"
  "${CMAKE_CURRENT_LIST_DIR}/tool/render/texture.cpp"
  "${CMAKE_CURRENT_LIST_DIR}/tool/render/world.cpp")
find_package(Threads REQUIRED)
target_link_libraries(tristereo_tool_support PUBLIC Threads::Threads)
