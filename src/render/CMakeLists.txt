# The render module (issue 4): meshes on the CPU (part B) and the GL stereo AR compositor (part A).
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
find_package(glfw3 3.3 REQUIRED)
find_package(assimp REQUIRED)

include(EmbedShaders)
set(SARPD_RENDER_SHADERS
    shaders/fullscreen.vert.glsl shaders/tool.vert.glsl
    shaders/tool.frag.glsl shaders/composite.frag.glsl shaders/hud.frag.glsl
    shaders/present.frag.glsl shaders/tool_warp.vert.glsl shaders/tool_warp.frag.glsl
    shaders/outline.vert.glsl shaders/outline.frag.glsl shaders/occluder.frag.glsl)
list(TRANSFORM SARPD_RENDER_SHADERS PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
set(SARPD_RENDER_SHADER_HEADER "${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_shaders.hpp")
sarpd_embed_shaders(OUTPUT "${SARPD_RENDER_SHADER_HEADER}" NAMESPACE sarpd::render::shaders
                    SOURCES ${SARPD_RENDER_SHADERS})

# Part B (meshes, no GL).
set(SARPD_RENDER_MESH_SOURCES mesh.cpp mesh_loader.cpp tool_mesh.cpp scene_meshes.cpp)
# Part A (GL core and compositor).
set(SARPD_RENDER_GL_SOURCES
    gl_check.cpp gl_context.cpp gl_objects.cpp gl_mesh.cpp gl_camera.cpp render_options.cpp
    hud.cpp tool_footprint.cpp vertex_warp.cpp silhouette_edges.cpp view_aligned_cylinder.cpp
    display_window.cpp
    occluder_shader.cpp vertex_warp_pass.cpp map_composite_pass.cpp stereo_ar_renderer.cpp)

sarpd_add_module(render
  SOURCES ${SARPD_RENDER_MESH_SOURCES} ${SARPD_RENDER_GL_SOURCES} "${SARPD_RENDER_SHADER_HEADER}"
  PUBLIC_DEPS sarpd::camera sarpd::kinematics sarpd::geometry sarpd::common opencv_core
              opencv_imgproc
  PRIVATE_DEPS PkgConfig::EPOXY glfw assimp::assimp fmt::fmt)
target_include_directories(sarpd_render PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")

if(SARPD_BUILD_TESTS)
  set(SARPD_RENDER_MESH_TESTS mesh_test.cpp mesh_loader_test.cpp tool_mesh_test.cpp
                              scene_meshes_test.cpp vertex_warp_test.cpp)
  foreach(test_source IN LISTS SARPD_RENDER_MESH_TESTS)
    if(NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${test_source}")
      list(REMOVE_ITEM SARPD_RENDER_MESH_TESTS ${test_source})
    endif()
  endforeach()
  if(SARPD_RENDER_MESH_TESTS)
    sarpd_add_test(render_mesh_test SOURCES ${SARPD_RENDER_MESH_TESTS}
                   DEPS sarpd::render sarpd::kinematics sarpd::geometry sarpd::camera)
  endif()
  # GL tests: headless EGL, each test makes its own context.
  sarpd_add_test(render_gl_test
    SOURCES gl_context_test.cpp gl_camera_test.cpp hud_test.cpp stereo_ar_renderer_test.cpp
            display_window_test.cpp
    DEPS sarpd::render sarpd::camera sarpd::kinematics PkgConfig::EPOXY fmt::fmt opencv_core
         opencv_imgproc opencv_imgcodecs opencv_calib3d)
  # The window test needs an X display: run it once more under Xvfb (installed by
  # scripts/install-deps.sh), where it cannot skip.
  find_program(SARPD_XVFB_RUN xvfb-run)
  if(SARPD_XVFB_RUN)
    add_test(NAME render_gl_test.window_under_xvfb
             COMMAND "${SARPD_XVFB_RUN}" -a "$<TARGET_FILE:render_gl_test>"
                     --gtest_filter=GlContext.HiddenWindowUnderX:DisplayWindow.*)
    set_tests_properties(render_gl_test.window_under_xvfb PROPERTIES LABELS integration)
  endif()
endif()
