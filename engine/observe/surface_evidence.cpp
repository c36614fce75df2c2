#include "engine/observe/surface_evidence.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>

#include "engine/core/camera.hpp"
#include "engine/grasp/patches.hpp"
#include "engine/core/raycast.hpp"

namespace beamgrasp {

namespace {

// Laser points hashed by cell, for "is one within r of p, seen from p's side".
class LaserIndex {
 public:
  LaserIndex(const LaserSurface& laser, double cell) : cell_(cell), points_(&laser.surface) {
    for (size_t i = 0; i < laser.surface.size(); ++i) cells_[key(laser.surface[i].world)].push_back(int(i));
  }
  bool observes(const Eigen::Vector3d& p, const Eigen::Vector3d& normal) const {
    const long x = cell_of(p.x()), y = cell_of(p.y()), z = cell_of(p.z());
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(pack(x + dx, y + dy, z + dz));
          if (it == cells_.end()) continue;
          for (int i : it->second) {
            const LaserPoint& l = (*points_)[size_t(i)];
            if ((l.world - p).squaredNorm() <= cell_ * cell_ && normal.dot(l.camera_centre - l.world) > 0) return true;
          }
        }
    return false;
  }

 private:
  long cell_of(double v) const { return long(std::floor(v / cell_)); }
  static long pack(long x, long y, long z) { return ((x & 0x1fffff) << 42) | ((y & 0x1fffff) << 21) | (z & 0x1fffff); }
  long key(const Eigen::Vector3d& p) const { return pack(cell_of(p.x()), cell_of(p.y()), cell_of(p.z())); }

  double cell_;
  const std::vector<LaserPoint>* points_;
  std::unordered_map<long, std::vector<int>> cells_;
};

// Per view: each pixel's distance to the silhouette's boundary (px).
cv::Mat boundary_distance(const cv::Mat& mask) {
  cv::Mat inner, boundary;
  cv::erode(mask, inner, cv::Mat());
  cv::bitwise_xor(mask, inner, boundary);  // the mask's own boundary pixels
  cv::Mat not_boundary = boundary == 0, dist;
  cv::distanceTransform(not_boundary, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  return dist;
}

void add_share(EvidenceShares& s, Evidence e, double area) {
  s.area += area;
  (e == Evidence::Laser ? s.laser : e == Evidence::Silhouette ? s.silhouette : s.none) += area;
}

void normalise(EvidenceShares& s) {
  if (s.area <= 0) return;
  s.laser /= s.area;
  s.silhouette /= s.area;
  s.none /= s.area;
}

}  // namespace

ViewCones::ViewCones(const Capture& capture, const std::vector<Silhouette>& silhouettes, const EvidenceSettings& s)
    : capture_(&capture), settings_(s), distance_(capture.views.size()) {
  tbb::parallel_for(size_t(0), std::min(capture.views.size(), silhouettes.size()), [&](size_t i) {
    if (!silhouettes[i].mask.empty()) distance_[i] = boundary_distance(silhouettes[i].mask);
  });
}

bool ViewCones::on_cone(size_t i, const Eigen::Vector3d& c, const Eigen::Vector3d& n, double across_cos,
                        Eigen::Vector3d* sight_out) const {
  if (i >= distance_.size() || distance_[i].empty()) return false;
  const View& v = capture_->views[i];
  const Eigen::Vector3d eye = camera_centre(v.camera_from_world);
  const Eigen::Vector3d sight = (c - eye).normalized();
  if (std::abs(n.dot(sight)) > across_cos) return false;
  const CameraModel& cam = capture_->camera_of(v);
  const auto uv = project(cam, v.camera_from_world, c);
  if (!uv) return false;
  const int u = int(std::lround(uv->x())), w = int(std::lround(uv->y()));
  if (u < 0 || w < 0 || u >= distance_[i].cols || w >= distance_[i].rows) return false;
  // A beam's width at this depth, in pixels: how far the meshed surface may sit off its cone.
  const double depth = (c - eye).norm();
  const double tolerance = settings_.boundary_px + cam.fx() * settings_.beam_size / depth;
  if (distance_[i].at<float>(w, u) > tolerance) return false;
  if (sight_out) *sight_out = sight;
  return true;
}

SurfaceEvidence surface_evidence(const TriangleMesh& surface, const Capture& capture,
                                 const std::vector<Silhouette>& silhouettes, const LaserSurface& laser,
                                 const EvidenceSettings& s) {
  const Facets facets = facet_geometry(surface);
  const size_t nt = surface.triangles.size();
  SurfaceEvidence out;
  out.facets.assign(nt, Evidence::None);
  const LaserIndex index(laser, s.laser_mm > 0 ? s.laser_mm : s.beam_size);
  const ViewCones cones(capture, silhouettes, s);
  tbb::parallel_for(size_t(0), nt, [&](size_t f) {
    const Eigen::Vector3d& c = facets.centroid[f];
    const Eigen::Vector3d& n = facets.normal[f];
    if (index.observes(c, n)) {
      out.facets[f] = Evidence::Laser;
      return;
    }
    for (size_t i = 0; i < cones.views(); ++i)
      if (cones.on_cone(i, c, n, s.across_cos)) {
        out.facets[f] = Evidence::Silhouette;
        return;
      }
  });
  for (size_t f = 0; f < nt; ++f) add_share(out.whole, out.facets[f], facets.area[f]);
  normalise(out.whole);
  return out;
}

std::vector<char> laser_observes(const Facets& facets, const std::vector<int>& which, const LaserSurface& laser,
                                 const EvidenceSettings& s) {
  const LaserIndex index(laser, s.laser_mm > 0 ? s.laser_mm : s.beam_size);
  std::vector<char> out(which.size());
  for (size_t k = 0; k < which.size(); ++k)
    out[k] = index.observes(facets.centroid[size_t(which[k])], facets.normal[size_t(which[k])]);
  return out;
}

std::vector<char> laser_observed(const SurfaceEvidence& evidence) {
  std::vector<char> out(evidence.facets.size());
  for (size_t f = 0; f < out.size(); ++f) out[f] = evidence.facets[f] == Evidence::Laser;
  return out;
}

std::vector<char> unobserved_facets(const Facets& facets, const SurfaceEvidence& evidence, double table_mm) {
  std::vector<char> out(facets.area.size());
  for (size_t f = 0; f < out.size(); ++f) {
    const bool observed = f < evidence.facets.size() && evidence.facets[f] == Evidence::Laser;
    const bool on_table = facets.centroid[f].z() < table_mm && facets.normal[f].z() < -0.7;
    out[f] = !observed && !on_table;
  }
  return out;
}

std::vector<ModelPoint> model_points(const TriangleMesh& surface, double spacing) {
  std::vector<ModelPoint> out;
  if (surface.triangles.empty() || spacing <= 0) return out;
  const Facets facets = facet_geometry(surface);
  const size_t nt = facets.area.size();
  Eigen::Vector3d lo = surface.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : surface.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  // Facet centroids hashed by cell for the nearest-facet search, cells a few facets across: with
  // 4 mm cells a 0.25 mm beam model's surface put ~1,000 centroids in each, and the search of a
  // 1 mm lattice took 0.4 s of a 2.4 s model (perf); any cell size gives the same nearest facet.
  double area = 0;
  for (double a : facets.area) area += a;
  const double facet_side = std::sqrt(area / double(std::max<size_t>(1, nt)));
  const double cell = std::clamp(3.0 * facet_side, spacing, 4.0);
  const Eigen::Array3i dims = (((hi - lo) / cell).array().floor().cast<int>() + 1);
  std::vector<std::vector<int>> cells(size_t(dims.prod()));
  auto cell_of = [&](const Eigen::Vector3d& p) {
    Eigen::Array3i c = ((p - lo) / cell).array().floor().cast<int>();
    return c.max(0).min(dims - 1).eval();
  };
  auto index = [&](const Eigen::Array3i& c) { return (size_t(c.z()) * dims.y() + c.y()) * dims.x() + c.x(); };
  for (size_t f = 0; f < nt; ++f) cells[index(cell_of(facets.centroid[f]))].push_back(int(f));
  RayScene scene;
  scene.add_mesh(surface, 0);
  scene.commit();
  const int nx = int((hi.x() - lo.x()) / spacing) + 1, ny = int((hi.y() - lo.y()) / spacing) + 1,
            nz = int((hi.z() - lo.z()) / spacing) + 1;
  // A slice of z per task, joined in order: the same list on any number of cores.
  std::vector<std::vector<ModelPoint>> slices(static_cast<size_t>(nz));
  tbb::parallel_for(0, nz, [&](int k) {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Eigen::Vector3d p = lo + spacing * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        if (!scene.inside(p)) continue;
        // Nearest centroid: rings of cells outward until the ring's near side is beyond the best.
        const Eigen::Array3i c = cell_of(p);
        double best = 1e30;
        int nearest = -1;
        for (int r = 0; r <= dims.maxCoeff(); ++r) {
          if (nearest >= 0 && (r - 1) * cell > std::sqrt(best)) break;
          for (int dz = -r; dz <= r; ++dz)
            for (int dy = -r; dy <= r; ++dy)
              for (int dx = -r; dx <= r; ++dx) {
                if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != r) continue;
                const Eigen::Array3i q = c + Eigen::Array3i(dx, dy, dz);
                if ((q < 0).any() || (q >= dims).any()) continue;
                for (int f : cells[index(q)]) {
                  const double d = (facets.centroid[size_t(f)] - p).squaredNorm();
                  if (d < best) best = d, nearest = f;
                }
              }
        }
        slices[size_t(k)].push_back({p, nearest});
      }
  });
  for (auto& slice : slices) out.insert(out.end(), slice.begin(), slice.end());
  return out;
}

UnobservedVolume unobserved_volume(const TriangleMesh& surface, const SurfaceEvidence& evidence, double spacing,
                                   double table_mm) {
  UnobservedVolume out;
  if (surface.triangles.empty() || spacing <= 0) return out;
  const std::vector<char> unobserved = unobserved_facets(facet_geometry(surface), evidence, table_mm);
  const std::vector<ModelPoint> points = model_points(surface, spacing);
  const long unseen = std::count_if(points.begin(), points.end(), [&](const ModelPoint& p) {
    return p.facet >= 0 && unobserved[size_t(p.facet)];
  });
  const double voxel = spacing * spacing * spacing;
  out.volume_mm3 = double(points.size()) * voxel;
  out.unobserved_mm3 = double(unseen) * voxel;
  return out;
}

std::vector<int> pad_facets(const Facets& facets, const Grasp& g, const Gripper& gripper, int side, double depth_mm) {
  const Pose& T = g.world_from_tool;
  const Pose tool_from_world = rigid_inverse(T);
  const Eigen::Vector3d y = rotate_vector(T, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d& contact = g.contacts[side].point;
  // Jaw 0 touches contacts[0] and closes along +y: its surface faces -y.
  const Eigen::Vector3d facing = side == 0 ? -y : y;
  std::vector<int> under;
  for (size_t f = 0; f < facets.area.size(); ++f) {
    if (facets.normal[f].dot(facing) <= 0) continue;
    const Eigen::Vector3d p = transform_point(tool_from_world, facets.centroid[f]);
    if (std::abs(p.x()) > gripper.jaw_width / 2 || p.z() > 0 || p.z() < -gripper.jaw_length) continue;
    if (std::abs((facets.centroid[f] - contact).dot(y)) > depth_mm) continue;
    under.push_back(int(f));
  }
  return under;
}

EvidenceShares pad_evidence(const Facets& facets, const SurfaceEvidence& evidence, const Grasp& g,
                            const Gripper& gripper, int side, double depth_mm) {
  EvidenceShares shares;
  for (int f : pad_facets(facets, g, gripper, side, depth_mm)) add_share(shares, evidence.facets[size_t(f)], facets.area[size_t(f)]);
  normalise(shares);
  return shares;
}

std::vector<std::array<EvidenceShares, 2>> grasp_evidence(const TriangleMesh& surface, const SurfaceEvidence& evidence,
                                                          const std::vector<Grasp>& grasps, const Gripper& gripper) {
  const Facets facets = facet_geometry(surface);
  std::vector<std::array<EvidenceShares, 2>> out;
  for (const Grasp& g : grasps)
    out.push_back({pad_evidence(facets, evidence, g, gripper, 0), pad_evidence(facets, evidence, g, gripper, 1)});
  return out;
}

}  // namespace beamgrasp
