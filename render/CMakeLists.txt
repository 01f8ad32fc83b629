# OpenGL objects, the canvas and offscreen rendering.
file(GLOB CAGELAB_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cagelab_render STATIC ${CAGELAB_RENDER_SOURCES})
target_include_directories(cagelab_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# No ImGui here: the UI is app/'s.
target_link_libraries(cagelab_render PUBLIC cagelab::core_precompiled cagelab_gl_deps nlohmann_json::nlohmann_json)
