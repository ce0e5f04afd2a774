find_package(glm REQUIRED)
find_package(OpenMP)

# sph::core: the physics (math, particles, kernels, neighbours, boundary, parameters, solvers).
# Links glm and OpenMP only, never OpenGL or a JSON library: it links and builds alone.
add_library(sph_core
  src/boundary/boundary_particles.cpp
  src/boundary/domain.cpp
  src/boundary/solid_walls.cpp
  src/geometry/placement.cpp
  src/geometry/polygon.cpp
  src/geometry/shapes.cpp
  src/geometry/solid.cpp
  src/geometry/triangle_mesh.cpp
  src/neighbors/neighbor_list.cpp
  src/neighbors/uniform_grid.cpp
  src/parallel/parallel_for.cpp
  src/params/param.cpp
  src/solvers/registry.cpp
  src/solvers/solver.cpp
  src/solvers/solver_base.cpp
  src/solvers/dfsph/dfsph_solver.cpp
  src/solvers/pbf/pbf_solver.cpp
  src/solvers/wcsph/wcsph_solver.cpp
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

# sph::io: scenes (include/sph/scene: files, the runner Simulation, emitters, sinks, probes) and
# files (include/sph/io: frame writers, checkpoints, atomic writes). Links nlohmann-json
# privately; still no OpenGL.
find_package(nlohmann_json REQUIRED)
set(SPH_DEFAULT_SCENE ${PROJECT_SOURCE_DIR}/scenes/dam_break_2d.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SPH_DEFAULT_SCENE})
file(READ ${SPH_DEFAULT_SCENE} SPH_DEFAULT_SCENE_TEXT)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/default_scene.inc
     CONTENT "constexpr const char* kDefaultSceneJson = R\"sphscene(@SPH_DEFAULT_SCENE_TEXT@)sphscene\";\n" @ONLY)
add_library(sph_io
  src/io/atomic_file.cpp
  src/io/checkpoint.cpp
  src/io/frame_writers.cpp
  src/scene/builtin_scenes.cpp
  src/scene/param_docs.cpp
  src/scene/scene.cpp
  src/scene/scene_loader.cpp
  src/scene/simulation.cpp
)
add_library(sph::io ALIAS sph_io)
target_include_directories(sph_io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(sph_io PUBLIC sph::core sph::geometry PRIVATE nlohmann_json::nlohmann_json sph_warnings)
set_target_properties(sph_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

# sph::geometry: solids bounded by triangle meshes from files (include/sph/geometry/mesh_solid.hpp),
# read with assimp and turned into a narrow-band distance field with OpenVDB. Built with them
# when they are found (SPH_MESH_SUPPORT, default ON); otherwise its functions refuse mesh solids
# with a message. Each library is confined to one .cpp: assimp to mesh_import.cpp, OpenVDB to
# mesh_shape.cpp (behind a pimpl), so nothing else compiles their headers.
option(SPH_MESH_SUPPORT "Mesh solids (assimp + OpenVDB) when the packages are found" ON)
set(SPH_HAVE_MESH OFF)
if(SPH_MESH_SUPPORT)
  find_package(assimp 5 CONFIG QUIET)
  # Debian ships OpenVDB's Find module only, outside the default path. It find_package()s TBB
  # and Boost iostreams as REQUIRED (a configure error when missing), so they are looked for first.
  set(_sph_vdb_modules /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB)
  if(EXISTS ${_sph_vdb_modules}/FindOpenVDB.cmake)
    list(APPEND CMAKE_MODULE_PATH ${_sph_vdb_modules})
  endif()
  find_package(Boost QUIET COMPONENTS iostreams)
  find_package(TBB QUIET)
  set(_sph_missing)
  if(NOT assimp_FOUND)
    list(APPEND _sph_missing libassimp-dev)
  endif()
  if(NOT Boost_IOSTREAMS_FOUND)
    list(APPEND _sph_missing libboost-iostreams-dev)
  endif()
  if(NOT TBB_FOUND)
    list(APPEND _sph_missing libtbb-dev)
  endif()
  if(NOT _sph_missing)
    # the module prints its own status lines ("COMPONENT = openvdb"), keep them out of the log;
    # it also sets BUILD_SHARED_LIBS ON in the caller's scope, undone here
    set(_sph_log_level ${CMAKE_MESSAGE_LOG_LEVEL})
    set(_sph_shared ${BUILD_SHARED_LIBS})
    set(CMAKE_MESSAGE_LOG_LEVEL WARNING)
    find_package(OpenVDB QUIET)
    set(CMAKE_MESSAGE_LOG_LEVEL ${_sph_log_level})
    set(BUILD_SHARED_LIBS ${_sph_shared})
    if(NOT OpenVDB_FOUND)
      list(APPEND _sph_missing libopenvdb-dev)
    endif()
  endif()
  if(_sph_missing)
    list(JOIN _sph_missing " " _sph_missing)
    message(STATUS "sphkit: mesh solids disabled: missing ${_sph_missing} (scripts/install-deps.sh installs them)")
  else()
    set(SPH_HAVE_MESH ON)
    message(STATUS "sphkit: mesh solids enabled (assimp ${assimp_VERSION}, OpenVDB ${OpenVDB_VERSION})")
  endif()
else()
  message(STATUS "sphkit: mesh solids disabled (SPH_MESH_SUPPORT=OFF)")
endif()
if(SPH_HAVE_MESH)
  add_library(sph_geometry STATIC src/geometry/mesh_import.cpp src/geometry/mesh_shape.cpp)
  target_link_libraries(sph_geometry PRIVATE assimp::assimp OpenVDB::openvdb)
else()
  add_library(sph_geometry STATIC src/geometry/mesh_unavailable.cpp)
endif()
add_library(sph::geometry ALIAS sph_geometry)
target_link_libraries(sph_geometry PUBLIC sph::core PRIVATE sph_warnings)
set_target_properties(sph_geometry PROPERTIES POSITION_INDEPENDENT_CODE ON)

# sph::mpi: the domain decomposition over MPI with Zoltan (include/sph/mpi, docs/mpi.md), only
# with SPH_MPI=ON. sph::core itself never includes MPI: solvers see the Decomposition interface.
# Debian: libopenmpi-dev openmpi-bin libtrilinos-zoltan-dev libptscotch-dev (Zoltan's CMake
# config names Scotch's libraries by path; scripts/install-deps.sh installs them with SPH_MPI=1).
if(SPH_MPI)
  enable_language(C)  # FindMPI's C component
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, not OpenMPI's deprecated C++ bindings
  find_package(MPI REQUIRED COMPONENTS C CXX)
  find_package(Zoltan CONFIG)
  if(NOT Zoltan_FOUND)
    message(FATAL_ERROR "SPH_MPI=ON needs Zoltan (Debian: libtrilinos-zoltan-dev libptscotch-dev; "
                        "SPH_MPI=1 scripts/install-deps.sh installs them)")
  endif()
  add_library(sph_mpi STATIC src/mpi/zoltan_decomposition.cpp)
  add_library(sph::mpi ALIAS sph_mpi)
  target_include_directories(sph_mpi SYSTEM PUBLIC ${Zoltan_INCLUDE_DIRS})
  target_link_libraries(sph_mpi PUBLIC sph::core MPI::MPI_C ${Zoltan_LIBRARIES} PRIVATE sph_warnings)
  # the C API only: without these mpi.h pulls in the C++ bindings, which libmpi does not carry
  target_compile_definitions(sph_mpi PUBLIC SPH_HAVE_MPI OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  message(STATUS "sphkit: MPI build (MPI ${MPI_C_VERSION}, Zoltan from ${Zoltan_DIR})")
endif()
