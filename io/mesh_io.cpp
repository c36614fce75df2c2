#include "io/mesh_io.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "base/error.hpp"
#include "io/input_file.hpp"
#include "io/limits.hpp"
#include "io/output_folder.hpp"

namespace beamgrasp::io {

namespace fs = std::filesystem;

namespace {

struct PlyElement {
  std::string name;
  std::uint64_t count = 0, row_bytes = 0;
  int properties = 0;
  bool list_last = false;  // the last property is a list (a face's vertex_indices)
  bool list_elsewhere = false;
};

// Each ASCII row holds its element's scalars, and a trailing list its count and that many numbers.
void check_ascii_rows(std::istream& in, const fs::path& file, const std::vector<PlyElement>& elements, int line_no) {
  std::string line;
  for (const PlyElement& e : elements) {
    if (e.list_elsewhere) return;  // a layout this check does not follow: Assimp's own checks
    for (std::uint64_t r = 0; r < e.count; ++r, ++line_no) {
      if (!std::getline(in, line))
        throw InputError(file.string(), "PLY ends before " + e.name + " row " + std::to_string(r));
      std::istringstream ls(line);
      std::vector<double> v;
      for (double x; ls >> x;) v.push_back(x);
      if (!ls.eof())
        throw InputError(file.string(), "PLY line " + std::to_string(line_no) + ": not a row of numbers");
      const size_t scalars = size_t(e.properties) - (e.list_last ? 1 : 0);
      const bool fits = e.list_last ? v.size() > scalars && v[scalars] >= 0 && v[scalars] == std::floor(v[scalars]) &&
                                          v.size() == scalars + 1 + size_t(v[scalars])
                                    : v.size() == scalars;
      if (!fits)
        throw InputError(file.string(), "PLY line " + std::to_string(line_no) + ": " + std::to_string(v.size()) +
                                            " numbers do not make a " + e.name + " row as the header declares it");
    }
  }
}

// What a PLY header declares, checked against the limits and against what the file can hold before
// Assimp allocates for it (a 188-byte header may claim 100,000,000 vertices).
void check_ply_header(const fs::path& file, std::uint64_t file_bytes) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  if (!std::getline(in, line)) return;
  std::string magic = line.substr(0, 3);
  for (char& c : magic) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (magic != "ply") return;  // not a PLY: Assimp's own checks (it matches "ply" in any case)
  // Assimp takes anything starting "ply" as a PLY, and loops on some such headers: exactly "ply".
  if (line != "ply" && line != "ply\r")
    throw InputError(file.string(), "a PLY's first line must be 'ply' alone");
  bool ascii = false;
  std::uint64_t header_bytes = line.size() + 1, least_body = 0;
  using Element = PlyElement;
  std::vector<Element> elements;
  const auto type_bytes = [](const std::string& t) -> std::uint64_t {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "double" || t == "float64") return 8;
    return 4;
  };
  for (int lines = 0; std::getline(in, line) && lines < 10000; ++lines) {
    header_bytes += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      std::string f;
      ls >> f;
      ascii = f == "ascii";
    } else if (word == "element") {
      Element e;
      std::string count;
      ls >> e.name >> count;
      if (count.empty() || count.find_first_not_of("0123456789") != std::string::npos || count.size() > 18)
        throw InputError(file.string(), "PLY header: element " + e.name + " has no valid count");
      e.count = std::stoull(count);
      const std::int64_t limit = e.name == "face" ? limits::kMaxMeshTriangles : limits::kMaxMeshVertices;
      if (e.count > std::uint64_t(limit))
        throw InputError(file.string(), "PLY header declares " + count + " " + e.name + " elements, over the limit of " +
                                            std::to_string(limit));
      elements.push_back(e);
    } else if (word == "property" && !elements.empty()) {
      std::string type;
      ls >> type;
      if (elements.back().list_last) elements.back().list_elsewhere = true;  // a property after a list
      if (type == "list") {
        std::string count_type;
        ls >> count_type;
        elements.back().row_bytes += type_bytes(count_type);  // a list may be empty: its count alone
        elements.back().list_last = true;
      } else {
        elements.back().row_bytes += type_bytes(type);
      }
      ++elements.back().properties;
    } else if (word == "end_header") {
      for (const Element& e : elements)
        // ASCII: each property at least one digit and one separator.
        least_body += e.count * (ascii ? 2 * std::uint64_t(std::max(e.properties, 1)) : e.row_bytes);
      if (header_bytes + least_body > file_bytes)
        throw InputError(file.string(), "PLY header declares more elements than the file's " +
                                            std::to_string(file_bytes) + " bytes can hold (at least " +
                                            std::to_string(header_bytes + least_body) + " bytes needed)");
      // ASCII rows as the header says: Assimp aborts (an assertion) on rows that do not match.
      if (ascii) check_ascii_rows(in, file, elements, lines + 3);
      return;
    }
  }
  // Assimp's PLY reader loops forever on a header that never ends (a fuzzer found it): refused here.
  throw InputError(file.string(), "PLY header has no end_header line (within 10,000 lines)");
}

}  // namespace

TriangleMesh read_mesh(const fs::path& file) {
  require_regular_file(file, "mesh file");
  if (std::int64_t(fs::file_size(file)) > limits::kMaxMeshFileBytes)
    throw InputError(file.string(), "mesh file is over the limit of " +
                                        std::to_string(limits::kMaxMeshFileBytes >> 20) + " MiB");
  check_ply_header(file, fs::file_size(file));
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

void commit(const fs::path& file, const std::string& body) { write_file_atomically(file, body); }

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
