// Scene export: a character and a cage as two named nodes, through assimp's exporter.
#include <assimp/scene.h>

#include <assimp/Exporter.hpp>
#include <memory>
#include <string>

#include "app/io/scene_import.h"
#include "cagelab/io/atomic_write.h"
#include "cagelab/io/text_parse.h"

namespace cagelab::app {
namespace {

// An assimp triangle mesh of `m`, owned by the scene it is put in.
aiMesh* to_ai_mesh(const Mesh& m, const char* name) {
  auto* a = new aiMesh;
  a->mName = name;
  a->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  a->mMaterialIndex = 0;
  a->mNumVertices = static_cast<unsigned>(m.V.rows());
  a->mVertices = new aiVector3D[a->mNumVertices];
  for (unsigned i = 0; i < a->mNumVertices; ++i)
    a->mVertices[i] =
        aiVector3D(static_cast<ai_real>(m.V(i, 0)), static_cast<ai_real>(m.V(i, 1)), static_cast<ai_real>(m.V(i, 2)));
  a->mNumFaces = static_cast<unsigned>(m.F.rows());
  a->mFaces = new aiFace[a->mNumFaces];
  for (unsigned f = 0; f < a->mNumFaces; ++f) {
    a->mFaces[f].mNumIndices = 3;
    a->mFaces[f].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) a->mFaces[f].mIndices[k] = static_cast<unsigned>(m.F(f, k));
  }
  return a;
}

}  // namespace

Status write_scene_file(const std::string& path, const Mesh& character, const Mesh& cage,
                        const std::string& character_name, const std::string& cage_name) {
  const std::string ext = io_detail::lower_extension(path);
  const char* format = ext == ".fbx" ? "fbxa" : ext == ".glb" ? "glb2" : ext == ".dae" ? "collada" : nullptr;
  if (!format) return Status::error(path + ": cannot write a scene of this type (use .fbx, .glb or .dae)");
  for (const Mesh* m : {&character, &cage}) {
    if (m->empty()) return Status::error(path + ": cannot write an empty mesh");
    if (!m->V.allFinite()) return Status::error(path + ": cannot write non-finite vertex positions");
    if (m->F.minCoeff() < 0 || m->F.maxCoeff() >= m->V.rows())
      return Status::error(path + ": a face index is out of range");
  }
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode("Root");
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial*[1];
  scene->mMaterials[0] = new aiMaterial;
  scene->mNumMeshes = 2;
  scene->mMeshes = new aiMesh*[2];
  scene->mMeshes[0] = to_ai_mesh(character, character_name.c_str());
  scene->mMeshes[1] = to_ai_mesh(cage, cage_name.c_str());
  scene->mRootNode->mNumChildren = 2;
  scene->mRootNode->mChildren = new aiNode*[2];
  const std::string* names[2] = {&character_name, &cage_name};
  for (unsigned i = 0; i < 2; ++i) {
    auto* n = new aiNode(*names[i]);
    n->mParent = scene->mRootNode;
    n->mNumMeshes = 1;
    n->mMeshes = new unsigned[1];
    n->mMeshes[0] = i;
    scene->mRootNode->mChildren[i] = n;
  }
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), format);
  if (!blob) return Status::error(path + ": cannot export the scene (" + std::string(exporter.GetErrorString()) + ")");
  if (blob->next) return Status::error(path + ": the exporter made several files; use a single-file format");
  return write_file_atomically(path, std::string(static_cast<const char*>(blob->data), blob->size));
}

}  // namespace cagelab::app
