#include "engine/carve/view_contour.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace beamgrasp {

namespace {

// Perpendicular distance (px) of the undistorted midpoint of the pixel side from p to q from the
// chord between the undistorted ends.
double chord_error_px(const CameraModel& cam, const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
  const auto n = undistort_pixels(cam, {p, 0.5 * (p + q), q});
  const Eigen::Vector2d chord = n[2] - n[0];
  const double len = chord.norm();
  if (!(len > 0)) return 0.0;
  const Eigen::Vector2d off = n[1] - n[0];
  const double dist = std::abs(chord.x() * off.y() - chord.y() * off.x()) / len;
  return dist * std::max(cam.fx(), cam.fy());
}

}  // namespace

int ViewContour::longest_straight_run(const CameraModel& cam, double tol) {
  if (!cam.has_distortion()) return 1 << 30;
  const double w = cam.width - 0.5, h = cam.height - 0.5;
  const Eigen::Vector2d corners[4] = {{-0.5, -0.5}, {w, -0.5}, {-0.5, h}, {w, h}};
  int run = 1 << 10;
  for (; run > 1; run /= 2) {
    bool ok = true;
    for (const auto& c : corners) {
      const double sx = c.x() < 0 ? 1 : -1, sy = c.y() < 0 ? 1 : -1;
      ok = ok && chord_error_px(cam, c, c + Eigen::Vector2d(sx * run, 0)) <= tol &&
           chord_error_px(cam, c, c + Eigen::Vector2d(0, sy * run)) <= tol;
    }
    if (ok) break;
  }
  return run;
}

ViewContour::ViewContour(const CameraModel& cam, const Pose& camera_from_world, const BoundarySegments& boundary,
                         const Eigen::Vector3d& aim, int bins_per_stack, double min_depth,
                         const kernels::KernelSet& k) {
  // 1. Every end point undistorted on its own, so an end shared by several segments gets the same
  // normalised coordinates in each (the contract that keeps the curves closed).
  const size_t n = boundary.size();
  std::vector<Eigen::Vector2d> px(2 * n);
  for (size_t k = 0; k < n; ++k) {
    px[2 * k] = {boundary.x0[k], boundary.y0[k]};
    px[2 * k + 1] = {boundary.x1[k], boundary.y1[k]};
  }
  const std::vector<Eigen::Vector2d> norm = undistort_pixels(cam, px, k);
  x0_.resize(n);
  y0_.resize(n);
  x1_.resize(n);
  y1_.resize(n);
  for (size_t k = 0; k < n; ++k) {
    x0_[k] = norm[2 * k].x();
    y0_[k] = norm[2 * k].y();
    x1_[k] = norm[2 * k + 1].x();
    y1_[k] = norm[2 * k + 1].y();
  }
  // 2. Per stack, the pencil and its bins.
  const kernels::ProjectionCamera pc = projection_camera(cam, camera_from_world);
  double aim_c[3];
  kernels::world_to_camera(pc, aim.x(), aim.y(), aim.z(), aim_c);
  for (int axis = 0; axis < 2; ++axis) {
    kernels::ContourPencil& p = pencil_[axis];
    p = {};
    p.camera = pc;
    p.axis = axis;
    p.x0 = x0_.data();
    p.y0 = y0_.data();
    p.x1 = x1_.data();
    p.y1 = y1_.data();
    p.segments = int(x0_.size());
    p.infinity_inside = boundary.infinity_inside ? 1 : 0;
    p.min_depth = min_depth;
    bin_stack(axis, Eigen::Vector3d(aim_c[0], aim_c[1], aim_c[2]), bins_per_stack, k);
  }
}

void ViewContour::bin_stack(int axis, const Eigen::Vector3d& aim_c, int bins, const kernels::KernelSet& k) {
  kernels::ContourPencil& p = pencil_[axis];
  const Eigen::Vector3d d(p.camera.R[axis], p.camera.R[3 + axis], p.camera.R[6 + axis]);
  Eigen::Vector3d e1 = aim_c - aim_c.dot(d) * d;
  if (!(e1.norm() > 1e-9)) e1 = d.unitOrthogonal();  // the aim on the axis: any direction will do
  e1.normalize();
  const Eigen::Vector3d e2 = d.cross(e1);
  for (int j = 0; j < 3; ++j) {
    p.d[j] = d[j];
    p.e1[j] = e1[j];
    p.e2[j] = e2[j];
  }
  // Each segment's arc of pencil angles, as one or two pieces [lo, hi] inside [-2, 2].
  const size_t n = x0_.size();
  struct Piece {
    double lo, hi;
    int segment;
  };
  std::vector<Piece> pieces;
  pieces.reserve(n + 16);
  Bins& b = bins_[axis];
  b = {};
  double lo_all = 3, hi_all = -3;
  // Every end point's angle at once (the kernel set's variant).
  std::vector<double> angle0(n), angle1(n);
  std::vector<unsigned char> degenerate0(n), degenerate1(n);
  k.pencil_angles(p.e1, p.e2, x0_.data(), y0_.data(), int(n), angle0.data(), degenerate0.data());
  k.pencil_angles(p.e1, p.e2, x1_.data(), y1_.data(), int(n), angle1.data(), degenerate1.data());
  for (size_t s = 0; s < n; ++s) {
    const bool deg0 = degenerate0[s] != 0, deg1 = degenerate1[s] != 0;
    const double t0 = angle0[s], t1 = angle1[s];
    double delta = t1 - t0;
    if (delta > 2) delta -= 4;
    if (delta < -2) delta += 4;
    if (deg0 || deg1 || std::abs(delta) > 2 - 1e-9) {
      b.always.push_back(int(s));  // through the vanishing direction: no arc to bin by
      continue;
    }
    double lo = std::min(t0, t0 + delta), hi = std::max(t0, t0 + delta);
    if (hi > 2) {
      pieces.push_back({lo, 2, int(s)});
      pieces.push_back({-2, hi - 4, int(s)});
    } else if (lo < -2) {
      pieces.push_back({-2, hi, int(s)});
      pieces.push_back({lo + 4, 2, int(s)});
    } else {
      pieces.push_back({lo, hi, int(s)});
    }
  }
  for (const Piece& q : pieces) {
    lo_all = std::min(lo_all, q.lo);
    hi_all = std::max(hi_all, q.hi);
  }
  if (pieces.empty()) lo_all = hi_all = 0;
  bins = std::max(1, bins);
  p.bins = bins;
  p.angle_lo = lo_all;
  p.angle_scale = hi_all > lo_all ? bins / (hi_all - lo_all) : 1.0;
  // Counting sort into bins, one bin of margin each side (the kernel's own rounding of a beam's
  // angle cannot then miss a segment).
  auto range = [&](const Piece& q, int& i0, int& i1) {
    i0 = std::max(0, int(std::floor((q.lo - p.angle_lo) * p.angle_scale)) - 1);
    i1 = std::min(bins - 1, int(std::floor((q.hi - p.angle_lo) * p.angle_scale)) + 1);
  };
  b.first.assign(size_t(bins) + 1, 0);
  for (const Piece& q : pieces) {
    int i0, i1;
    range(q, i0, i1);
    for (int i = i0; i <= i1; ++i) ++b.first[size_t(i) + 1];
  }
  for (int i = 0; i < bins; ++i) b.first[size_t(i) + 1] += b.first[size_t(i)];
  b.segment.resize(size_t(b.first[size_t(bins)]));
  std::vector<int> fill(b.first.begin(), b.first.end() - 1);
  for (const Piece& q : pieces) {
    int i0, i1;
    range(q, i0, i1);
    for (int i = i0; i <= i1; ++i) b.segment[size_t(fill[size_t(i)]++)] = q.segment;
  }
  p.bin_first = b.first.data();
  p.bin_segment = b.segment.data();
  p.always = b.always.data();
  p.always_count = int(b.always.size());
}

GrownRim grown_rim(double outward_px) {
  if (!(outward_px > 0.5)) return {0, std::max(outward_px, 0.0)};
  const int grow = int(std::ceil(outward_px - 0.5));
  return {grow, outward_px - grow};
}

cv::Mat grow_mask(const cv::Mat& mask, int grown_px) {
  if (grown_px <= 0) return mask;
  cv::Mat grown;
  cv::dilate(mask, grown, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * grown_px + 1, 2 * grown_px + 1)));
  return grown;
}

BoundarySegments view_boundary(const CameraModel& cam, const cv::Mat& mask, OutsideImage outside,
                               const cv::Mat& coverage, double outward_px) {
  if (!(outward_px > 0)) return coverage.empty() ? pixel_boundary(mask, outside, ViewContour::longest_straight_run(cam))
                                                 : subpixel_boundary(mask, coverage, outside);
  const GrownRim rim = grown_rim(outward_px);
  if (rim.grown_px == 0) return subpixel_boundary(mask, coverage, outside, outward_px);
  // The grey levels say nothing of the grown ring: its crossings half way, moved by the rest.
  return subpixel_boundary(grow_mask(mask, rim.grown_px), cv::Mat(), outside, rim.remainder_px);
}

ViewContour view_contour(const CameraModel& cam, const Pose& camera_from_world, const BoundarySegments& boundary,
                         const BeamModel& m, double min_depth, const kernels::KernelSet& k) {
  // About one bin per beam of a stack: a beam then meets the few segments around its own line.
  const int bins = std::clamp(std::max(m.nx_beams(), m.ny_beams()), 256, 1 << 16);
  return ViewContour(cam, camera_from_world, boundary, 0.5 * (m.lo + m.hi), bins, min_depth, k);
}

ViewContour view_contour(const CameraModel& cam, const Pose& camera_from_world, const cv::Mat& mask,
                         OutsideImage outside, const BeamModel& m, double min_depth, const cv::Mat& coverage,
                         const kernels::KernelSet& k, double outward_px) {
  return view_contour(cam, camera_from_world, view_boundary(cam, mask, outside, coverage, outward_px), m, min_depth, k);
}

void carve_view_contour(const BeamModel& m, const ViewContour& view, const CarveSettings& s, BeamData& d) {
  const kernels::SegmentSideTest test = s.kernels->segment_side_test;
  carve_every_beam(m, d, [&](const kernels::BeamLine& line, kernels::IntervalList in, kernels::IntervalBuffer& out) {
    return kernels::carve_beam_contour_with(test, view.pencil(line.axis), line, in.ends, in.count,
                                            s.single_interval ? 1 : 0, out.ends, out.capacity, &out.count);
  });
}

}  // namespace beamgrasp
