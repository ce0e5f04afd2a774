find_package(CLI11 REQUIRED)
add_executable(sphkit
  main.cpp
  cmd_run.cpp
  cmd_info.cpp
  cmd_validate.cpp
  cmd_bench.cpp
  scene_input.cpp
  checkpoint_manifest.cpp
)
find_package(nlohmann_json REQUIRED)
target_link_libraries(sphkit PRIVATE sph::io sph::validation CLI11::CLI11 nlohmann_json::nlohmann_json sph_warnings)
target_compile_definitions(sphkit PRIVATE SPH_VERSION="${PROJECT_VERSION}" SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(SPH_MPI)
  # `mpirun -n N sphkit run SCENE` (docs/mpi.md)
  target_sources(sphkit PRIVATE mpi_run.cpp)
  target_link_libraries(sphkit PRIVATE sph::mpi)
endif()

# `sphkit view` and `sphkit render` when the viewer is built. apps/viewer is configured after
# this folder, so the check runs at the end of the top-level configure.
function(sphkit_add_viewer_commands)
  if(TARGET sph_viewer)
    target_sources(sphkit PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/cmd_view.cpp ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/cmd_render.cpp)
    target_link_libraries(sphkit PRIVATE sph_viewer)
    target_compile_definitions(sphkit PRIVATE SPH_HAVE_VIEWER)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL sphkit_add_viewer_commands)
