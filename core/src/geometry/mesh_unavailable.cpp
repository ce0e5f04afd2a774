// sph::geometry without assimp and OpenVDB: mesh solids are refused with one clear message.
#include "sph/geometry/geometry_error.hpp"
#include "sph/geometry/mesh_solid.hpp"

namespace sph {

namespace {

[[noreturn]] void noMeshSupport() {
  throw GeometryError("file",
                      "sphkit was built without mesh support (assimp and OpenVDB were not found when it was "
                      "configured; scripts/install-deps.sh installs libassimp-dev, libopenvdb-dev and "
                      "libboost-iostreams-dev, then configure again)");
}

}  // namespace

bool meshSupport() {
  return false;
}
TriangleMesh readMeshFile(const std::string&) {
  noMeshSupport();
}
std::shared_ptr<const MeshShape> makeMeshShape(TriangleMesh, const MeshSdfOptions&, const std::string&, double) {
  noMeshSupport();
}
Solid<3> loadMeshSolid(const std::string&, const MeshSdfOptions&, const Placement<3>&, Interior) {
  noMeshSupport();
}

}  // namespace sph
