#include "hycol/mesh_loader.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <filesystem>

#include "hycol/error.hpp"

namespace hycol {

std::shared_ptr<const TriangleMesh> load_mesh(const std::string& path, const Eigen::Vector3d& scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": mesh file not found");
  Assimp::Importer importer;
  // Points and lines carry no volume; drop them rather than fail.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // assimp rotates Z_UP COLLADA files into its own Y-up convention. URDF tools
  // (RViz, MoveIt's geometric_shapes) use the file's axes as they are,
  // so keep them; the <unit> scale is still applied.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // PreTransformVertices bakes the node hierarchy (DAE units, instancing) into the vertices.
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                aiProcess_PreTransformVertices);
  if (scene == nullptr) throw InputError(path + ": cannot read mesh: " + importer.GetErrorString());
  auto mesh = std::make_shared<TriangleMesh>();
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* in = scene->mMeshes[m];
    const auto base = static_cast<std::uint32_t>(mesh->vertices.size());
    for (unsigned v = 0; v < in->mNumVertices; ++v) {
      const aiVector3D& p = in->mVertices[v];
      mesh->vertices.emplace_back(scale.x() * p.x, scale.y() * p.y, scale.z() * p.z);
    }
    for (unsigned f = 0; f < in->mNumFaces; ++f) {
      const aiFace& face = in->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh->triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  if (mesh->triangles.empty()) throw InputError(path + ": mesh has no triangles");
  for (const auto& v : mesh->vertices)
    if (!v.allFinite()) throw InputError(path + ": mesh has a non-finite vertex");
  return mesh;
}

std::shared_ptr<const TriangleMesh> MeshCache::get(const std::string& path, const Eigen::Vector3d& scale) {
  const auto key = std::make_tuple(path, scale.x(), scale.y(), scale.z());
  auto it = meshes_.find(key);
  if (it != meshes_.end()) return it->second;
  auto mesh = load_mesh(path, scale);
  meshes_.emplace(key, mesh);
  return mesh;
}

}  // namespace hycol
