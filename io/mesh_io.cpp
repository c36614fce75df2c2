#include "io/mesh_io.hpp"

#include <cstdint>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "engine/errors.hpp"
#include "io/limits.hpp"

namespace beamgrasp::io {

namespace fs = std::filesystem;

TriangleMesh read_mesh(const fs::path& file) {
  if (fs::is_directory(file)) throw InputError(file.string(), "is a folder, not a mesh file");
  if (!fs::is_regular_file(file)) throw InputError(file.string(), "mesh file does not exist");
  if (std::int64_t(fs::file_size(file)) > limits::kMaxMeshFileBytes)
    throw InputError(file.string(), "mesh file is over the limit of " +
                                        std::to_string(limits::kMaxMeshFileBytes >> 20) + " MiB");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_DropNormals | aiProcess_SortByPType | aiProcess_ValidateDataStructure);
  if (!scene || !scene->mRootNode)
    throw InputError(file.string(), std::string("cannot read mesh: ") + importer.GetErrorString());
  TriangleMesh out;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (std::int64_t(out.vertices.size()) + mesh->mNumVertices > limits::kMaxMeshVertices ||
        std::int64_t(out.triangles.size()) + mesh->mNumFaces > limits::kMaxMeshTriangles)
      throw InputError(file.string(), "mesh is over the limit of " + std::to_string(limits::kMaxMeshVertices) +
                                          " vertices and " + std::to_string(limits::kMaxMeshTriangles) + " triangles");
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned i = 0; i < mesh->mNumVertices; ++i)
      out.vertices.emplace_back(mesh->mVertices[i].x, mesh->mVertices[i].y, mesh->mVertices[i].z);
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      for (unsigned k = 0; k < 3; ++k)
        if (face.mIndices[k] >= mesh->mNumVertices)
          throw InputError(file.string(), "face " + std::to_string(f) + " names vertex " +
                                              std::to_string(face.mIndices[k]) + " of " +
                                              std::to_string(mesh->mNumVertices));
      out.triangles.emplace_back(base + int(face.mIndices[0]), base + int(face.mIndices[1]),
                                 base + int(face.mIndices[2]));
    }
  }
  if (out.triangles.empty()) throw InputError(file.string(), "mesh has no triangles");
  for (const auto& v : out.vertices)
    if (!v.allFinite()) throw InputError(file.string(), "mesh has a non-finite vertex");
  return out;
}

namespace {

template <class T>
void put(std::ostream& out, T value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));  // x86-64: little-endian
}

void commit(const fs::path& file, const std::string& body) {
  if (!file.parent_path().empty()) fs::create_directories(file.parent_path());
  const fs::path tmp = file.parent_path() / (file.filename().string() + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(file.string(), "cannot open for writing");
    out << body;
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError(file.string(), "write failed");
    }
  }
  fs::rename(tmp, file);
}

}  // namespace

void write_ply(const fs::path& file, const TriangleMesh& mesh, const std::vector<Eigen::Vector3i>& colours) {
  const bool coloured = !colours.empty() && colours.size() == mesh.triangles.size();
  std::ostringstream out(std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\ncomment beamgrasp, units mm\n"
      << "element vertex " << mesh.vertices.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\n";
  if (coloured) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out << "end_header\n";
  for (const auto& v : mesh.vertices) {
    put(out, static_cast<float>(v.x()));
    put(out, static_cast<float>(v.y()));
    put(out, static_cast<float>(v.z()));
  }
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    put(out, static_cast<std::uint8_t>(3));
    for (int k = 0; k < 3; ++k) put(out, static_cast<std::int32_t>(mesh.triangles[i][k]));
    if (coloured)
      for (int k = 0; k < 3; ++k) put(out, static_cast<std::uint8_t>(colours[i][k]));
  }
  commit(file, out.str());
}

void write_point_ply(const fs::path& file, const std::vector<Eigen::Vector3d>& points) {
  std::ostringstream out(std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\ncomment beamgrasp, units mm\n"
      << "element vertex " << points.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "end_header\n";
  for (const auto& v : points) {
    put(out, static_cast<float>(v.x()));
    put(out, static_cast<float>(v.y()));
    put(out, static_cast<float>(v.z()));
  }
  commit(file, out.str());
}

}  // namespace beamgrasp::io
