// Triangle mesh files: PLY, STL and OBJ in (through Assimp), binary PLY out.
#pragma once

#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "engine/core/mesh.hpp"

namespace beamgrasp::io {

// Reads a triangle mesh (PLY, STL or OBJ; polygons are triangulated, duplicate vertices joined).
// Throws InputError naming the file when it cannot be read or holds no triangles.
TriangleMesh read_mesh(const std::filesystem::path& file);

// Writes binary little-endian PLY atomically (temporary name, then rename). Optional per-face
// colours (r, g, b in 0..255), one per triangle.
void write_ply(const std::filesystem::path& file, const TriangleMesh& mesh,
               const std::vector<Eigen::Vector3i>& face_colours = {});

// Writes a point cloud as binary PLY, atomically.
void write_point_ply(const std::filesystem::path& file, const std::vector<Eigen::Vector3d>& points);

}  // namespace beamgrasp::io
