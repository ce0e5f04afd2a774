# Tests of scene files, the sphkit command and its output (label cli).
sph_add_gtest(scene_tests cli scene_test.cpp)
target_link_libraries(scene_tests PRIVATE sph::io)
target_compile_definitions(scene_tests PRIVATE SPH_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
