# Viewer tests: open real windows (Xvfb + Mesa llvmpipe under `make test`), read pixels back.
if(NOT TARGET sph_viewer)
  message(STATUS "sphkit viewer tests: skipped (the viewer is not built)")
  return()
endif()
add_executable(viewer_tests
  viewer_test_util.cpp
  geometry_test.cpp
  window_test.cpp
  render_test.cpp
)
target_link_libraries(viewer_tests PRIVATE sph_viewer sph_glad glfw GTest::gtest GTest::gtest_main)
if(TARGET sphkit)  # `sphkit view` / `sphkit render` end to end
  target_compile_definitions(viewer_tests PRIVATE SPHKIT_EXE="$<TARGET_FILE:sphkit>"
                                                  SPH_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
  add_dependencies(viewer_tests sphkit)
endif()
# The windows share one X server: run the tests of this executable one after another.
gtest_discover_tests(viewer_tests PROPERTIES LABELS viewer RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)
