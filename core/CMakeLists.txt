find_package(glm REQUIRED)
find_package(OpenMP)

add_library(sph_core
  src/box_boundary.cpp
  src/builtin_scenes.cpp
  src/parallel.cpp
  src/uniform_grid.cpp
  src/wcsph_solver.cpp
)
add_library(sph::core ALIAS sph_core)
target_include_directories(sph_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_core PUBLIC glm::glm PRIVATE sph_warnings)
target_compile_definitions(sph_core PUBLIC GLM_FORCE_XYZW_ONLY $<$<BOOL:${SPH_USE_DOUBLE}>:SPH_USE_DOUBLE>)
if(OpenMP_CXX_FOUND)
  target_link_libraries(sph_core PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(sph_core PUBLIC SPH_HAVE_OPENMP)
else()
  message(WARNING "OpenMP not found: sphkit will run on one thread")
endif()
set_target_properties(sph_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
