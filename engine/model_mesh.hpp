// The combined model's surface: marching tetrahedra over the beam grid.
//
// Nodes sit at the beam centres (x_i, y_j, z_k), padded by one outside layer so the surface is
// closed. A node holds, for each stack, the signed distance along its beam to that beam's nearest
// interval end (positive inside), clamped to 8 beam sizes; it is inside the model when both are
// positive. An edge's vertex is where it first leaves either stack, each stack's distance
// interpolated on its own: on an x (y) edge, which runs along an x (y) beam, that is the interval end
// itself, so the surface passes through the carved ends; where a clamped distance says only that
// the end lies somewhere between the nodes, the midpoint. (Interpolating the smaller of the two
// distances instead put the surface 0.5-2 px inside the silhouettes it was carved from.) Each cube
// is split into six tetrahedra around its main diagonal (the same split everywhere, so faces
// conform), and no value is exactly zero, which makes the mesh closed and edge-manifold.
#pragma once

#include "engine/beam_volume.hpp"
#include "engine/mesh.hpp"

namespace beamgrasp {

TriangleMesh extract_model_mesh(const BeamModel& m, const BeamData& d);

// The beam endpoints that lie on the model's surface: both ends of every interval, on the beam's
// centre line, kept only where the other stack agrees the point is in the model.
std::vector<Eigen::Vector3d> beam_surface_points(const BeamModel& m, const BeamData& d);

}  // namespace beamgrasp
