// Holes only where the evidence holds. A dark region inside a view's outline looks the same whether
// it is the pad seen through a hole or a shadow on the object (the dino's, or a bore's own wall in
// shade), so the silhouette keeps it filled as a candidate (engine/silhouette/silhouette.hpp) and this step
// confirms it with independent evidence: the laser. Each table point T the laser lit ends two
// lines proven empty: the light's path from the laser to T, and the laser camera's line of sight
// to T. A table point that projects into a candidate confirms it when this view's own line of
// sight to T is proven empty too: it lies within `max_angle_deg` of one of those lines (so it runs
// beside it through the same opening), or the laser-carved model is free along it
// (`line_is_free`). Then the view's pixel there sees the table through the object, and the whole
// candidate is a through-hole. Behind a shadow, the line to T runs through the object, where no
// laser evidence reaches, so a shadow is never confirmed so.
// A weaker class of evidence confirms what the strong one cannot reach (a view looking through a
// propped nut's bore at 45 degrees, where only that view's own hole would clear the line): the
// table behind the candidate is lit (`min_points` table points project into it) and no lit point
// of the object's surface does (into the candidate shrunk by `refute_margin_px`, at most
// `max_refuting` of them, for triangulation noise at its rim). A shadow on a surface the laser
// reached holds lit surface points; a through-hole cannot. A capture without laser frames carves
// no candidate: the hull errs towards keeping material, as a hull must.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/camera.hpp"
#include "engine/core/capture.hpp"
#include "engine/laser/laser.hpp"
#include "engine/core/pose.hpp"
#include "kernels/camera_project.hpp"

namespace beamgrasp {

struct HoleEvidenceSettings {
  double max_angle_deg = 8.0;   // between this view's line to T and a line the laser proved empty
  int min_points = 3;           // table points that must confirm a candidate
  bool weak_evidence = true;    // also: the table lit behind it and no lit surface in it
  int refute_margin_px = 2;     // the candidate shrunk by this for the surface test
  int max_refuting = 1;         // lit surface points tolerated in it (outliers)
  int max_tries = 400;          // table points tested per candidate at most (spread over all of them)
};

// Whether the segment from `a` to `b` (world, mm) is free of the model.
using LineIsFree = std::function<bool(const Eigen::Vector3d& a, const Eigen::Vector3d& b)>;

struct ConfirmedHoles {
  cv::Mat mask;                 // 8-bit, 255 in the confirmed candidates; empty when none
  int confirmed = 0;            // candidates confirmed (by either class of evidence)
  int confirmed_weakly = 0;     // of which by the weak class alone
  int candidates = 0;           // candidates examined
  int table_points = 0;         // table points projecting into a candidate
  int lines_tested = 0, lines_free = 0;
};

// A table point with the start of each line the laser proved empty up to it (world, mm).
struct TableSighting {
  Eigen::Vector3d point;
  Eigen::Vector3d camera_centre;               // the laser frame's camera
  std::optional<Eigen::Vector3d> light_origin; // where the light fanned out from, when known
};

// The table sightings of a capture's laser points.
std::vector<TableSighting> table_sightings(const Capture& capture, const std::vector<LaserPoint>& table);

// What a view sees of its candidates does not depend on the model, so it is found as the data
// arrive: the candidates labelled when the view comes, the laser points under them as each frame
// comes (ModelStream, engine/model/model_pipeline.hpp). Only the lines of sight wait for the carved model.

// A view's candidates, labelled over their bounding box (widened by the shrinking's reach; the
// whole image cost 1.7 ms a view, for a box a few percent of it) and shrunk for the weak class.
struct HoleCandidates {
  cv::Size image;                                 // the view's image size
  cv::Rect box;                                   // where `labels` and `shrunk` lie in it
  cv::Mat labels;                                 // 32-bit, 0 outside, 1..count in a candidate
  cv::Mat shrunk;                                 // 8-bit: the candidates eroded by refute_margin_px
  int count = 0;                                  // candidates
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();  // the view's camera centre (world, mm)
  kernels::ProjectionCamera camera{};             // the view's camera, for the kernels' projection
  int label_at(int u, int v) const {              // image pixel (u, v); 0 outside the box
    return box.contains({u, v}) ? labels.at<int>(v - box.y, u - box.x) : 0;
  }
};

// `hole_candidates`: 8-bit, 255 candidate (count 0 when empty).
HoleCandidates label_hole_candidates(const cv::Mat& hole_candidates, const CameraModel& cam,
                                     const Pose& camera_from_world, const HoleEvidenceSettings& s = {});

// What some laser points (one frame's, say) show of a view's candidates. A point is under the
// pixel nearest its projection (engine/core/camera.hpp's project(), rounded as std::lround rounds).
struct CandidateHits {
  std::vector<std::pair<int, int>> under;  // (label, index in `table`) of each table point under a candidate, in order
  std::vector<int> refuting;               // per label: surface points in its shrunk part (the weak class)
};
// Whether any world point in the box [lo, hi] can project (engine/core/camera.hpp's project()) within a
// pixel of `pixels`: false only when none can. A whole frame's points are ruled out at once this
// way (a frame's stripe crosses few of a view's candidate holes). How: with every corner in front
// of the camera, the box's pinhole image is the convex hull of its corners' images; the lens moves
// a point of it by at most a bound taken term by term from the lens polynomial (|k1| R + |k2| R^2
// + |k3| R^3 times r, plus 3 (|p1| + |p2|) R in each coordinate, R the largest squared radius
// there); when the hull and the pixels lie farther apart than that along some axis (the image's,
// or across a hull edge), no point can land there. A corner behind or near the camera: true.
bool box_may_project_into(const kernels::ProjectionCamera& camera, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                          const cv::Rect& pixels);

CandidateHits hits_on_candidates(const HoleCandidates& c, const std::vector<LaserPoint>& table,
                                 const std::vector<LaserPoint>& surface, const HoleEvidenceSettings& s = {});

// A view's candidates with every frame's hits, in frame order: what confirm_holes judges.
struct HoleCandidateSight {
  HoleCandidates candidates;
  std::vector<std::vector<const TableSighting*>> under;  // per label, in table order
  std::vector<int> refuting;                            // per label
};
// Adds one frame's hits; `frame_table` is that frame's first table sighting (its hits' indices
// count from it), and must outlive the sight.
void add_hits(HoleCandidateSight& sight, const CandidateHits& hits, const TableSighting* frame_table);

// The candidates the table sightings confirm, with the model as `line_is_free` sees it now.
ConfirmedHoles confirm_holes(const HoleCandidateSight& sight, const LineIsFree& line_is_free,
                             const HoleEvidenceSettings& s = {});

}  // namespace beamgrasp
