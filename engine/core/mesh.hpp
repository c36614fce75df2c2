// Triangle meshes: vertices (mm) and triangles as vertex index triples, counter-clockwise seen
// from outside (outward normals by the right-hand rule).
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "engine/core/pose.hpp"

namespace beamgrasp {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;   // (nv), mm
  std::vector<Eigen::Vector3i> triangles;  // (nt), vertex indices
};

// Appends b to a (indices shifted).
void append_mesh(TriangleMesh& a, const TriangleMesh& b);

TriangleMesh transformed(const TriangleMesh& mesh, const Pose& b_from_a);

// Signed volume by the divergence theorem (positive for outward-oriented closed meshes), mm^3.
double mesh_volume(const TriangleMesh& mesh);

// The centroid of the volume a closed mesh bounds (of uniform density: its centre of mass), by the
// divergence theorem over tetrahedra from the origin; nullopt when it bounds no volume.
std::optional<Eigen::Vector3d> volume_centroid(const TriangleMesh& mesh);

// Axis-aligned bounds; returns false for an empty mesh.
bool mesh_bounds(const TriangleMesh& mesh, Eigen::Vector3d& lo, Eigen::Vector3d& hi);

// True when every edge is shared by exactly two triangles, used once in each direction (closed,
// edge-manifold and consistently oriented).
bool is_closed_manifold(const TriangleMesh& mesh);

}  // namespace beamgrasp
