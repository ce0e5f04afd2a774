find_package(CLI11 REQUIRED)
add_executable(sphkit
  main.cpp
  cmd_run.cpp
  cmd_info.cpp
  cmd_validate.cpp
  cmd_bench.cpp
  scene_input.cpp
)
find_package(nlohmann_json REQUIRED)
target_link_libraries(sphkit PRIVATE sph::io sph::validation CLI11::CLI11 nlohmann_json::nlohmann_json sph_warnings)
target_compile_definitions(sphkit PRIVATE SPH_VERSION="${PROJECT_VERSION}" SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
