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
//
// With `carved_from` (the silhouettes the beams were carved from, in any order) the edges along no
// beam (z edges, diagonals, edges to a cube's centre) take their vertex from the silhouettes
// themselves: where the edge leaves them, by bisection on the masks read bilinearly (their
// half-level line, not the carving's pixel staircase, which would tilt flat faces' facets), whenever
// they bound it there (the edge's outside end outside one of them, its inside end inside it);
// elsewhere (the laser's carving, a confirmed hole) the rule above. Then a face with one corner inside (or one outside) off its Kuhn
// diagonal is cut along the other diagonal, through that corner, and its cubes are split into
// twelve tetrahedra around their centre (inside when the silhouettes hold it): the vertex on that
// diagonal lands on the model's edge instead of bevelling it off. Without them, a top between two
// beam rows is put half way, and rims are bevelled: the surface sat up to 1.5 px inside its
// silhouettes in a side view (up to 0.6 px with them, on the bundled captures).
#pragma once

#include "engine/carve/beam_volume.hpp"
#include "engine/core/mesh.hpp"

namespace beamgrasp {

// `outward_px`: the silhouettes' boundary as the carve moved it out (subpixel_boundary).
TriangleMesh extract_model_mesh(const BeamModel& m, const BeamData& d,
                                const std::vector<kernels::SilhouetteView>& carved_from = {}, double outward_px = 0.0);

// The beam endpoints that lie on the model's surface: both ends of every interval, on the beam's
// centre line, kept only where the other stack agrees the point is in the model.
std::vector<Eigen::Vector3d> beam_surface_points(const BeamModel& m, const BeamData& d);

}  // namespace beamgrasp
