#include "robot/cycle/calibration_fits.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace beamgrasp::robot {

Pose average_pose(const std::vector<Pose>& poses) {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (const Pose& p : poses) {
    t += p.topRightCorner<3, 1>();
    m += p.topLeftCorner<3, 3>();
  }
  // The rotation nearest the mean matrix.
  return make_pose(nearest_rotation(m), t / double(poses.size()));
}

Eigen::Vector4d least_squares_plane(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= double(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const Eigen::Vector3d n = es.eigenvectors().col(0).normalized();
  Eigen::Vector4d pl;
  pl << n, -n.dot(mean);
  return pl;
}

PlaneFit robust_plane(const std::vector<Eigen::Vector3d>& pts, double inlier_mm, unsigned seed) {
  PlaneFit best;
  if (pts.size() < 3) return best;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, pts.size() - 1);
  for (int it = 0; it < 400; ++it) {
    const Eigen::Vector3d a = pts[pick(rng)], b = pts[pick(rng)], c = pts[pick(rng)];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-6) continue;
    const Eigen::Vector3d u = n.normalized();
    int count = 0;
    for (const auto& p : pts) count += std::abs(u.dot(p - a)) < inlier_mm;
    if (count > best.inliers) {
      best.inliers = count;
      best.plane << u, -u.dot(a);
    }
  }
  std::vector<Eigen::Vector3d> in;
  for (int pass = 0; pass < 2; ++pass) {
    in.clear();
    for (const auto& p : pts)
      if (std::abs(best.plane.head<3>().dot(p) + best.plane[3]) < inlier_mm) in.push_back(p);
    if (in.size() < 3) return best;
    best.plane = least_squares_plane(in);
  }
  best.inliers = int(in.size());
  double ss = 0;
  for (const auto& p : in) ss += std::pow(best.plane.head<3>().dot(p) + best.plane[3], 2);
  best.rms = std::sqrt(ss / double(in.size()));
  return best;
}

Pose exp_pose(const Eigen::Matrix<double, 6, 1>& x) {
  Pose p = Pose::Identity();
  const Eigen::Vector3d w = x.head<3>();
  if (w.norm() > 0) p.topLeftCorner<3, 3>() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  p.topRightCorner<3, 1>() = x.tail<3>();
  return p;
}

JointModel refine_jointly(const JointModel& start, const std::vector<Pose>& base_from_flange,
                          const std::vector<std::vector<cv::Point3f>>& object_points,
                          const std::vector<std::vector<cv::Point2f>>& image_points, double* rms_px) {
  constexpr int kParams = 8 + 12;  // fx fy cx cy k1 k2 p1 p2, two pose increments
  using Vec = Eigen::Matrix<double, kParams, 1>;
  auto model_of = [&](const Vec& x) {
    JointModel m = start;
    m.camera.K(0, 0) += x[0];
    m.camera.K(1, 1) += x[1];
    m.camera.K(0, 2) += x[2];
    m.camera.K(1, 2) += x[3];
    m.camera.dist[0] += x[4];
    m.camera.dist[1] += x[5];
    m.camera.dist[2] += x[6];
    m.camera.dist[3] += x[7];
    m.flange_from_camera = start.flange_from_camera * exp_pose(x.segment<6>(8));
    m.robot_from_board = start.robot_from_board * exp_pose(x.segment<6>(14));
    return m;
  };
  size_t n = 0;
  for (const auto& v : image_points) n += v.size();
  auto residuals = [&](const Vec& x) {
    const JointModel m = model_of(x);
    Eigen::VectorXd r(2 * n);
    size_t k = 0;
    for (size_t i = 0; i < image_points.size(); ++i) {
      const Pose camera_from_board = rigid_inverse(base_from_flange[i] * m.flange_from_camera) * m.robot_from_board;
      for (size_t j = 0; j < image_points[i].size(); ++j) {
        const cv::Point3f& o = object_points[i][j];
        const auto uv = project(m.camera, camera_from_board, Eigen::Vector3d(o.x, o.y, o.z));
        r[2 * k] = uv ? uv->x() - image_points[i][j].x : 1e3;
        r[2 * k + 1] = uv ? uv->y() - image_points[i][j].y : 1e3;
        ++k;
      }
    }
    return r;
  };
  Vec x = Vec::Zero();
  Eigen::VectorXd r = residuals(x);
  double cost = r.squaredNorm(), lambda = 1e-3;
  // Central-difference steps, each on its parameter's scale.
  Vec h;
  h << 1e-3, 1e-3, 1e-3, 1e-3, 1e-6, 1e-6, 1e-7, 1e-7, 1e-7, 1e-7, 1e-7, 1e-5, 1e-5, 1e-5, 1e-7, 1e-7, 1e-7, 1e-5,
      1e-5, 1e-5;
  for (int it = 0; it < 30; ++it) {
    Eigen::MatrixXd jac(2 * n, kParams);
    for (int p = 0; p < kParams; ++p) {
      Vec a = x, b = x;
      a[p] += h[p];
      b[p] -= h[p];
      jac.col(p) = (residuals(a) - residuals(b)) / (2 * h[p]);
    }
    const Eigen::MatrixXd jtj = jac.transpose() * jac;
    const Eigen::VectorXd jtr = jac.transpose() * r;
    bool improved = false, converged = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::MatrixXd a = jtj;
      a.diagonal() += lambda * jtj.diagonal();
      const Vec step = a.ldlt().solve(-jtr);
      const Eigen::VectorXd r2 = residuals(x + step);
      if (r2.squaredNorm() < cost) {
        converged = cost - r2.squaredNorm() < 1e-10 * cost;
        x += step;
        r = r2;
        cost = r2.squaredNorm();
        lambda = std::max(1e-9, lambda / 10);
        improved = true;
      } else {
        lambda *= 10;
      }
    }
    if (!improved || converged) break;
  }
  *rms_px = std::sqrt(cost / double(n));
  return model_of(x);
}

std::vector<double> per_image_rms(const JointModel& m, const std::vector<Pose>& base_from_flange,
                                  const std::vector<std::vector<cv::Point3f>>& object_points,
                                  const std::vector<std::vector<cv::Point2f>>& image_points) {
  std::vector<double> out;
  for (size_t i = 0; i < image_points.size(); ++i) {
    const Pose camera_from_board = rigid_inverse(base_from_flange[i] * m.flange_from_camera) * m.robot_from_board;
    double ss = 0;
    for (size_t j = 0; j < image_points[i].size(); ++j) {
      const cv::Point3f& o = object_points[i][j];
      const auto uv = project(m.camera, camera_from_board, Eigen::Vector3d(o.x, o.y, o.z));
      ss += uv ? std::pow(uv->x() - image_points[i][j].x, 2) + std::pow(uv->y() - image_points[i][j].y, 2) : 1e6;
    }
    out.push_back(std::sqrt(ss / double(std::max<size_t>(1, image_points[i].size()))));
  }
  return out;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace beamgrasp::robot
