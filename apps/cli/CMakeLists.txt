add_executable(sphkit main.cpp)
target_link_libraries(sphkit PRIVATE sph::core sph_warnings)
target_compile_definitions(sphkit PRIVATE SPH_VERSION="${PROJECT_VERSION}")
