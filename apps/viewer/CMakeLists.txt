# The OpenGL viewer: the only part of sphkit that links GLFW, GLAD, OpenGL and Dear ImGui.
#
# Needs (Debian): libglfw3-dev, libimgui-dev (with libstb-dev), libgl-dev, libegl-dev, libpng-dev, and glad2 in the project
# venv (.venv/bin/python -m glad); scripts/install-deps.sh installs them. When any is missing
# the viewer is skipped with a message and the rest of sphkit builds as usual.

set(SPH_VIEWER_AVAILABLE OFF PARENT_SCOPE)
set(_missing "")

find_package(glfw3 3.3 QUIET)
if(NOT glfw3_FOUND)
  list(APPEND _missing "GLFW >= 3.3 (libglfw3-dev)")
endif()
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL QUIET COMPONENTS OpenGL EGL)
if(NOT OpenGL_FOUND OR NOT TARGET OpenGL::EGL)
  list(APPEND _missing "OpenGL and EGL (libgl-dev, libegl-dev)")
endif()
find_package(PNG QUIET)
if(NOT PNG_FOUND)
  list(APPEND _missing "libpng (libpng-dev)")
endif()
find_path(SPH_IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui)
find_library(SPH_IMGUI_LIBRARY imgui)
find_library(SPH_STB_LIBRARY stb)  # Debian's libimgui.a uses the shared stb_truetype/stb_rect_pack
find_file(SPH_IMGUI_GLFW_BACKEND imgui_impl_glfw.cpp
  PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH)
find_file(SPH_IMGUI_GL3_BACKEND imgui_impl_opengl3.cpp
  PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH)
if(NOT SPH_IMGUI_INCLUDE_DIR OR NOT SPH_IMGUI_LIBRARY OR NOT SPH_STB_LIBRARY OR NOT SPH_IMGUI_GLFW_BACKEND OR NOT SPH_IMGUI_GL3_BACKEND)
  list(APPEND _missing "Dear ImGui with its GLFW/OpenGL3 backend sources (libimgui-dev)")
endif()
set(SPH_GLAD_PYTHON "${CMAKE_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH "Python with glad2 installed")
if(EXISTS "${SPH_GLAD_PYTHON}")
  execute_process(COMMAND "${SPH_GLAD_PYTHON}" -c "import glad" RESULT_VARIABLE _glad_rc OUTPUT_QUIET ERROR_QUIET)
else()
  set(_glad_rc 1)
endif()
if(NOT _glad_rc EQUAL 0)
  list(APPEND _missing "glad2 in ${SPH_GLAD_PYTHON}")
endif()

if(_missing)
  list(JOIN _missing ", " _missing_text)
  message(STATUS "sphkit viewer: SKIPPED, missing ${_missing_text}. "
                 "Run scripts/install-deps.sh to install them, or configure with -DSPH_BUILD_VIEWER=OFF.")
  return()
endif()

# GLAD for OpenGL 3.3 core, generated into the build folder (offline: --reproducible).
set(_glad_dir "${CMAKE_CURRENT_BINARY_DIR}/glad")
if(NOT EXISTS "${_glad_dir}/src/gl.c")
  message(STATUS "sphkit viewer: generating GLAD (OpenGL 3.3 core) in ${_glad_dir}")
  execute_process(
    COMMAND "${SPH_GLAD_PYTHON}" -m glad --quiet --reproducible --api gl:core=3.3 --out-path "${_glad_dir}" c
    RESULT_VARIABLE _gen_rc OUTPUT_VARIABLE _gen_out ERROR_VARIABLE _gen_out)
  if(NOT _gen_rc EQUAL 0 OR NOT EXISTS "${_glad_dir}/src/gl.c")
    message(STATUS "sphkit viewer: SKIPPED, GLAD generation failed: ${_gen_out}")
    return()
  endif()
endif()
set_source_files_properties("${_glad_dir}/src/gl.c" PROPERTIES LANGUAGE CXX)
add_library(sph_glad STATIC "${_glad_dir}/src/gl.c")
target_include_directories(sph_glad SYSTEM PUBLIC "${_glad_dir}/include")
set_target_properties(sph_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Dear ImGui from Debian plus its GLFW and OpenGL 3 backends, compiled from the package's
# documentation folder.
add_library(sph_imgui STATIC "${SPH_IMGUI_GLFW_BACKEND}" "${SPH_IMGUI_GL3_BACKEND}")
target_include_directories(sph_imgui SYSTEM PUBLIC "${SPH_IMGUI_INCLUDE_DIR}" "${SPH_IMGUI_INCLUDE_DIR}/backends")
target_link_libraries(sph_imgui PUBLIC "${SPH_IMGUI_LIBRARY}" "${SPH_STB_LIBRARY}" glfw OpenGL::GL ${CMAKE_DL_LIBS})

add_library(sph_viewer
  src/camera.cpp
  src/color_map.cpp
  src/egl_context.cpp
  src/gl_context.cpp
  src/image.cpp
  src/meshes.cpp
  src/shader.cpp
  src/particle_renderer.cpp
  src/simulation_view.cpp
  src/viewer_app.cpp
  src/ui_panel.cpp
  src/viewer.cpp
)
add_library(sph::viewer ALIAS sph_viewer)
target_include_directories(sph_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_viewer PUBLIC sph::core PRIVATE sph::io sph_glad sph_imgui glfw OpenGL::GL OpenGL::EGL PNG::PNG
                                   sph_warnings)
target_compile_definitions(sph_viewer PRIVATE SPH_VIEWER_SHADER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/shaders")
# The tests drive the window class directly (internal headers under src/).
target_include_directories(sph_viewer INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)

add_executable(sphkit-view main.cpp)
target_link_libraries(sphkit-view PRIVATE sph_viewer sph_warnings)

set(SPH_VIEWER_AVAILABLE ON PARENT_SCOPE)
message(STATUS "sphkit viewer: enabled (GLFW ${glfw3_VERSION}, ImGui from ${SPH_IMGUI_LIBRARY})")
