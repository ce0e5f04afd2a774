# sph::validation: the validation cases (validation/scenes, validation/data), used by
# `sphkit validate` and by tests/validation. The report itself comes from validation/report.py.
find_package(nlohmann_json REQUIRED)
add_library(sph_validation STATIC src/validation.cpp)
add_library(sph::validation ALIAS sph_validation)
target_include_directories(sph_validation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_validation PUBLIC sph::io PRIVATE nlohmann_json::nlohmann_json sph_warnings)
target_compile_definitions(sph_validation PRIVATE SPH_VALIDATION_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
