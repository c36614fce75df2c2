// The combined model's surface: marching tetrahedra over the beam grid.
//
// Nodes sit at the beam centres (x_i, y_j, z_k), padded by one outside layer so the surface is
// closed. A node's value is the signed distance, along each beam through it, to that beam's nearest
// interval end (positive inside), the smaller of the X beam's and the Y beam's, clamped to one
// beam size: so crossings along x and y fall on the continuous interval ends. Each cube is split
// into six tetrahedra around its main diagonal (the same split everywhere, so faces conform), and
// no value is exactly zero, which makes the mesh closed and edge-manifold.
#pragma once

#include "engine/beam_volume.hpp"
#include "engine/mesh.hpp"

namespace beamgrasp {

TriangleMesh extract_model_mesh(const BeamModel& m, const BeamData& d);

// The beam endpoints that lie on the model's surface: both ends of every interval, on the beam's
// centre line, kept only where the other stack agrees the point is in the model.
std::vector<Eigen::Vector3d> beam_surface_points(const BeamModel& m, const BeamData& d);

}  // namespace beamgrasp
