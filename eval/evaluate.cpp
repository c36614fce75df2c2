#include "eval/evaluate.hpp"

#include <cmath>

#include "engine/core/raycast.hpp"

namespace beamgrasp {

ModelAccuracy evaluate_model(const BeamModel& m, const BeamData& d, const TriangleMesh& model_mesh,
                             const TriangleMesh& truth_in_world) {
  RayScene truth;
  truth.add_mesh(truth_in_world, 1);
  truth.commit();
  ModelAccuracy a;
  int both = 0, either = 0, missed = 0;
  for (int k = 0; k < m.nz; ++k)
    for (int j = 0; j < m.ny; ++j)
      for (int i = 0; i < m.nx; ++i) {
        const Eigen::Vector3d p(m.x_centre(i), m.y_centre(j), m.z_centre(k));
        const bool in_model = model_contains(m, d, p);
        const bool in_truth = truth.inside(p);
        a.model_nodes += in_model;
        a.true_nodes += in_truth;
        both += in_model && in_truth;
        either += in_model || in_truth;
        missed += in_truth && !in_model;
      }
  a.iou = either ? double(both) / either : 0.0;
  a.missed_fraction = a.true_nodes ? double(missed) / a.true_nodes : 0.0;
  // Top surface: cast down each column through both meshes.
  RayScene model;
  model.add_mesh(model_mesh, 1);
  model.commit();
  double sum2 = 0;
  int n = 0;
  const Eigen::Vector3d down(0, 0, -1);
  for (int j = 0; j < m.ny; ++j)
    for (int i = 0; i < m.nx; ++i) {
      const Eigen::Vector3d top(m.x_centre(i), m.y_centre(j), m.hi.z() + 10);
      const RayHit ht = truth.intersect(top, down), hm = model.intersect(top, down);
      if (!ht.hit || !hm.hit) continue;
      const double zt = top.z() - ht.t, zm = top.z() - hm.t;
      if (zt < 0.5) continue;
      sum2 += (zm - zt) * (zm - zt);
      ++n;
    }
  a.top_rms = n ? std::sqrt(sum2 / n) : 0.0;
  return a;
}

double solid_iou(const TriangleMesh& a, const TriangleMesh& b, double spacing) {
  Eigen::Vector3d alo, ahi, blo, bhi;
  if (!mesh_bounds(a, alo, ahi) || !mesh_bounds(b, blo, bhi)) return 0.0;
  RayScene sa, sb;
  sa.add_mesh(a, 0);
  sa.commit();
  sb.add_mesh(b, 0);
  sb.commit();
  const Eigen::Vector3d lo = alo.cwiseMin(blo), hi = ahi.cwiseMax(bhi);
  long long both = 0, either = 0;
  for (double x = lo.x() + spacing / 2; x < hi.x(); x += spacing)
    for (double y = lo.y() + spacing / 2; y < hi.y(); y += spacing)
      for (double z = lo.z() + spacing / 2; z < hi.z(); z += spacing) {
        const Eigen::Vector3d p(x, y, z);
        const bool in_a = sa.inside(p), in_b = sb.inside(p);
        both += in_a && in_b;
        either += in_a || in_b;
      }
  return either > 0 ? double(both) / double(either) : 0.0;
}

}  // namespace beamgrasp
