#include "io/multiview_import.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/error.hpp"
#include "engine/core/parallel_each.hpp"
#include "engine/core/printable_text.hpp"
#include "engine/silhouette/object_extent.hpp"
#include "engine/silhouette/silhouette.hpp"
#include "io/limits.hpp"
#include "io/capture_io.hpp"
#include "io/image_file.hpp"
#include "io/input_file.hpp"
#include "io/json_fields.hpp"
#include "io/output_folder.hpp"

namespace beamgrasp::io {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path par_file_of(const fs::path& p, const char* suffix) {
  if (fs::is_regular_file(p)) {
    if (std::string(suffix) == "_par.txt") return p;
    const std::string stem = p.filename().string();
    const auto cut = stem.rfind("_par.txt");
    return p.parent_path() / (stem.substr(0, cut) + suffix);
  }
  if (!fs::is_directory(p)) throw InputError(p.string(), "no such folder or file");
  for (const auto& e : fs::directory_iterator(p)) {
    const std::string n = e.path().filename().string();
    if (n.size() > std::string(suffix).size() && n.compare(n.size() - std::string(suffix).size(), std::string::npos, suffix) == 0)
      return e.path();
  }
  return {};
}

std::string stem_of(const std::string& name) { return fs::path(name).stem().string(); }

bool named_in(const std::string& name, const std::vector<std::string>& list) {
  for (const auto& n : list)
    if (n == name || n == stem_of(name) || stem_of(n) == stem_of(name)) return true;
  return false;
}

}  // namespace

fs::path image_beside(const fs::path& dir, const std::string& stem) {
  for (const char* ext : {".png", ".jpg", ".jpeg", ".ppm", ".pgm", ".bmp", ".tif", ".tiff"}) {
    const fs::path p = dir / (stem + ext);
    if (fs::exists(p)) return p;
  }
  return {};
}

std::vector<SourceView> read_middlebury(const fs::path& folder_or_par) {
  const fs::path par = par_file_of(folder_or_par, "_par.txt");
  if (par.empty()) throw InputError(folder_or_par.string(), "no *_par.txt file (a Middlebury folder has one)");
  std::istringstream in(read_regular_file(par, "text file", limits::kMaxJsonFileBytes));
  if (!in) throw InputError(par.string(), "cannot open");
  int n = 0;
  if (!(in >> n) || n <= 0) throw InputError(par.string(), "the first line must be the view count");
  std::vector<SourceView> out;
  std::string line;
  std::getline(in, line);
  for (int i = 0; i < n; ++i) {
    if (!std::getline(in, line)) throw InputError(par.string(), "has " + std::to_string(i) + " views, the first line says " + std::to_string(n));
    std::istringstream ls(line);
    SourceView v;
    double k[9], r[9], t[3];
    ls >> v.name;
    for (double& x : k) ls >> x;
    for (double& x : r) ls >> x;
    for (double& x : t) ls >> x;
    const std::string where = par.string() + " line " + std::to_string(i + 2);
    if (!ls) throw InputError(where, "expected name, 9 K, 9 R and 3 t numbers");
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        v.K(a, b) = k[3 * a + b];
        v.R(a, b) = r[3 * a + b];
      }
    if (!v.K.allFinite()) throw InputError(where, "K is not finite");
    check_pinhole_matrix(v.K, where);  // at import, naming the line, not when the capture is modelled
    // Printed to ~1e-6, and the capture format asks for 1e-6: the nearest rotation, but only of
    // what is a rotation to print precision (all zeros would silently become the identity).
    if (!v.R.allFinite() || (v.R.transpose() * v.R - Eigen::Matrix3d::Identity()).norm() > 1e-3 || v.R.determinant() <= 0)
      throw InputError(where, "R is not a rotation (R^T R must be the identity and det R = +1, to 1e-3)");
    if (!std::isfinite(t[0]) || !std::isfinite(t[1]) || !std::isfinite(t[2])) throw InputError(where, "t is not finite");
    v.R = nearest_rotation(v.R);
    v.t = Eigen::Vector3d(t[0], t[1], t[2]);
    v.image = par.parent_path() / v.name;
    out.push_back(v);
  }
  for (int extra = n + 2; std::getline(in, line); ++extra)
    if (line.find_first_not_of(" \t\r") != std::string::npos)
      throw InputError(par.string() + " line " + std::to_string(extra),
                       "a view beyond the " + std::to_string(n) + " that the first line counts");
  return out;
}

fs::path middlebury_good_views_file(const fs::path& folder_or_par) {
  return par_file_of(folder_or_par, "_good_silhouette_images.txt");
}

std::vector<std::string> middlebury_good_views(const fs::path& folder_or_par) {
  const fs::path f = par_file_of(folder_or_par, "_good_silhouette_images.txt");
  std::vector<std::string> out;
  if (f.empty() || !fs::exists(f)) return out;
  std::istringstream in(read_regular_file(f, "text file", limits::kMaxJsonFileBytes));
  for (std::string name; in >> name;) out.push_back(name);
  return out;
}

SourceView decompose_projection(const Eigen::Matrix<double, 3, 4>& P, const std::string& where) {
  if (!P.allFinite() || P.leftCols<3>().determinant() == 0.0)
    throw InputError(where, "the projection matrix is degenerate (its left 3x3 is singular)");
  cv::Mat p_cv;
  cv::eigen2cv(P, p_cv);
  cv::Mat k_cv, r_cv, c_cv;
  cv::decomposeProjectionMatrix(p_cv, k_cv, r_cv, c_cv);
  Eigen::Matrix3d K, R;
  Eigen::Vector4d C4;
  cv::cv2eigen(k_cv, K);
  cv::cv2eigen(r_cv, R);
  cv::cv2eigen(c_cv, C4);
  // K R = M up to scale; make K's diagonal positive (negating the matching rows of R) and R a
  // rotation (a negative overall scale of P flips all three).
  for (int i = 0; i < 3; ++i)
    if (K(i, i) < 0) {
      K.col(i) *= -1;
      R.row(i) *= -1;
    }
  if (R.determinant() < 0) R = -R;
  K /= K(2, 2);
  K(1, 0) = K(2, 0) = K(2, 1) = 0;  // zero by the decomposition, up to rounding
  const Eigen::Vector3d C = C4.head<3>() / C4[3];
  SourceView v;
  v.K = K;
  v.R = nearest_rotation(R);
  v.t = -v.R * C;
  return v;
}

std::vector<SourceView> read_projection_matrices(const fs::path& source, const fs::path& image_dir_in) {
  std::vector<SourceView> out;
  auto add = [&](const std::string& stem, const std::vector<double>& p, const std::string& where, const fs::path& dir) {
    if (p.size() != 12) throw InputError(where, "expected 12 numbers (a 3x4 projection matrix), found " + std::to_string(p.size()));
    Eigen::Matrix<double, 3, 4> P;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 4; ++b) P(a, b) = p[size_t(4 * a + b)];
    SourceView v = decompose_projection(P, where);
    const fs::path image = fs::path(stem).has_extension() && fs::exists(dir / stem) ? dir / stem : image_beside(dir, stem_of(stem));
    if (image.empty()) throw InputError(where, "no image named " + stem + " in " + dir.string());
    v.image = image;
    v.name = image.filename().string();
    out.push_back(v);
  };
  if (fs::is_directory(source)) {
    const fs::path dir = image_dir_in.empty() ? source : image_dir_in;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(source)) {
      const std::string ext = e.path().extension().string();
      if (ext == ".P" || ext == ".p" || (ext == ".txt" && !image_beside(dir, e.path().stem().string()).empty()))
        files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) throw InputError(source.string(), "no NAME.P or NAME.txt projection files with images");
    for (const fs::path& f : files) {
      std::istringstream in(read_regular_file(f, "text file", limits::kMaxJsonFileBytes));
      std::vector<double> p;
      for (std::string w; in >> w;) {
        char* end = nullptr;
        const double x = std::strtod(w.c_str(), &end);
        if (end && *end == '\0') p.push_back(x);
        else if (!p.empty()) throw InputError(f.string(), "not a number: " + w);
      }
      add(f.stem().string(), p, f.string(), dir);
    }
  } else {
    std::istringstream in(read_regular_file(source, "text file", limits::kMaxJsonFileBytes));
    if (!in) throw InputError(source.string(), "cannot open");
    const fs::path dir = image_dir_in.empty() ? source.parent_path() : image_dir_in;
    int line_no = 0, counted = -1, count_line = 0;
    for (std::string line; std::getline(in, line);) {
      ++line_no;
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ls(line);
      std::string name;
      ls >> name;
      if (name.empty()) continue;
      std::vector<double> p;
      for (double x; ls >> x;) p.push_back(x);
      // A leading line holding only the view count (the Oxford and Middlebury files have one).
      if (out.empty() && counted < 0 && p.empty() && name.find_first_not_of("0123456789") == std::string::npos &&
          name.size() <= 6) {
        counted = std::stoi(name);
        count_line = line_no;
        continue;
      }
      add(name, p, source.string() + " line " + std::to_string(line_no), dir);
    }
    if (out.empty()) throw InputError(source.string(), "no views (lines of: image p11 ... p34)");
    if (counted >= 0 && counted != int(out.size()))
      throw InputError(source.string() + " line " + std::to_string(count_line),
                       "counts " + std::to_string(counted) + " views, the file has " + std::to_string(out.size()));
  }
  return out;
}

Eigen::Matrix3d up_rotation(const std::string& up) {
  // Columns: where the capture's x, y, z come from, so that the source axis `up` becomes +z.
  Eigen::Vector3d u;
  if (up == "x") u = Eigen::Vector3d::UnitX();
  else if (up == "y") u = Eigen::Vector3d::UnitY();
  else if (up == "z") u = Eigen::Vector3d::UnitZ();
  else if (up == "-x") u = -Eigen::Vector3d::UnitX();
  else if (up == "-y") u = -Eigen::Vector3d::UnitY();
  else if (up == "-z") u = -Eigen::Vector3d::UnitZ();
  else throw InputError("ImportSettings::up", "must be x, y, z, -x, -y or -z, not '" + up + "'");
  // A right-handed frame (a, b, u): capture = M source with rows a, b, u.
  const Eigen::Vector3d a = std::abs(u.x()) > 0.5 ? Eigen::Vector3d(u.y(), u.z(), u.x()) : Eigen::Vector3d(u.z(), u.x(), u.y());
  const Eigen::Vector3d b = u.cross(a);
  Eigen::Matrix3d m;
  m.row(0) = a.transpose();
  m.row(1) = b.transpose();
  m.row(2) = u.transpose();
  return m;
}

Eigen::Vector3d up_from_cameras(const std::vector<SourceView>& views) {
  if (views.empty()) return Eigen::Vector3d::UnitZ();
  // Each camera's image-up (-y) in the source frame, and its centre.
  Eigen::Vector3d up = Eigen::Vector3d::Zero(), mean = Eigen::Vector3d::Zero();
  for (const SourceView& v : views) up += -v.R.row(1).transpose();
  if (!(up.norm() > 1e-9)) throw InputError("--up auto", "the cameras' image-up directions cancel out: give --up");
  up.normalize();
  // The ring is of the cameras that look across up, not along it (a view from straight above is
  // not on the turntable's circle).
  std::vector<Eigen::Vector3d> centres;
  for (const SourceView& v : views)
    if (std::abs(v.R.row(2).dot(up)) < std::cos(30.0 * M_PI / 180.0)) {
      centres.push_back(-v.R.transpose() * v.t);
      mean += centres.back();
    }
  if (!centres.empty()) mean /= double(centres.size());
  if (centres.size() >= 4) {
    // A ring (a turntable, a circle of cameras): its normal is a better up than the mean.
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& c : centres) cov += (c - mean) * (c - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
    if (ev[0] < 0.05 * ev[1]) {
      Eigen::Vector3d n = eig.eigenvectors().col(0);
      if (n.dot(up) < 0) n = -n;
      if (n.dot(up) > std::cos(60.0 * M_PI / 180.0)) up = n;  // the ring is across the images' up, as a turntable's is
    }
  }
  return up;
}

namespace {

// The rotation taking `up` (source) to +z, with the source's x (or y) kept in the x-z plane.
Eigen::Matrix3d rotation_to_up(const Eigen::Vector3d& up) {
  Eigen::Vector3d a = std::abs(up.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  a = (a - a.dot(up) * up).normalized();
  Eigen::Matrix3d m;
  m.row(0) = a.transpose();
  m.row(1) = up.cross(a).transpose();
  m.row(2) = up.transpose();
  return m;
}

// The box (capture frame, mm) of points that at least `fraction` of the views see inside their image:
// sampled on a grid around the point nearest every optical axis.
Workspace common_field_of_view(const std::vector<View>& views, const std::vector<CameraModel>& cams, double fraction) {
  // The point nearest every view's ray through its image's middle (least squares). Not the optical
  // axes: a projection matrix may put the principal point far off the image (the Oxford dinosaur's
  // lies 1,000 px above it), and its axis then misses what the view looks at.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  std::vector<double> reach;
  for (size_t i = 0; i < views.size(); ++i) {
    const Pose w = rigid_inverse(views[i].camera_from_world);
    const CameraModel& cam = cams[i];
    const Eigen::Vector3d middle(0.5 * (cam.width - 1), 0.5 * (cam.height - 1), 1.0);
    const Eigen::Vector3d o = w.topRightCorner<3, 1>(),
                          d = (w.topLeftCorner<3, 3>() * cam.K.inverse() * middle).normalized();
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d * d.transpose();
    A += P;
    b += P * o;
  }
  const Eigen::Vector3d centre = A.ldlt().solve(b);
  for (size_t i = 0; i < views.size(); ++i) {
    const Pose w = rigid_inverse(views[i].camera_from_world);
    const double dist = (w.topRightCorner<3, 1>() - centre).norm();
    const CameraModel& c = cams[i];
    const double half = 0.5 * std::hypot(double(c.width), double(c.height)) / std::min(c.K(0, 0), c.K(1, 1));
    reach.push_back(dist * half);
  }
  std::sort(reach.begin(), reach.end());
  const double r = reach[reach.size() / 2];
  constexpr int kGrid = 40;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  const size_t need = std::max<size_t>(1, size_t(std::ceil(fraction * double(views.size()) - 1e-9)));
  for (int a = 0; a < kGrid; ++a)
    for (int bb = 0; bb < kGrid; ++bb)
      for (int c = 0; c < kGrid; ++c) {
        const Eigen::Vector3d p = centre + r * (Eigen::Vector3d(a, bb, c) * (2.0 / (kGrid - 1)) - Eigen::Vector3d::Ones());
        size_t seen = 0;
        for (size_t i = 0; i < views.size() && seen < need; ++i) {
          const auto px = project(cams[i], views[i].camera_from_world, p, 0.0);
          if (px && px->x() >= -0.5 && px->y() >= -0.5 && px->x() <= cams[i].width - 0.5 && px->y() <= cams[i].height - 0.5)
            ++seen;
        }
        if (seen >= need) {
          lo = lo.cwiseMin(p);
          hi = hi.cwiseMax(p);
        }
      }
  if (!(lo.x() <= hi.x())) throw InputError("ImportSettings::box", "the views share no field of view: give the workspace");
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(r / (kGrid - 1));
  return Workspace{lo - pad, hi + pad};
}

}  // namespace

namespace {

// A camera with skew (u = fx x + s y + cx, as a decomposed projection matrix has) made one without:
// each row of the image (and mask) shifted by -(s / fy)(v - v_mid), and cx moved to match, so that
// every point projects where it did, shifted along its row. The shift is zero at the middle row
// and at most |s| h / (2 fy) px at the top and bottom, where the border is replicated. False when
// there was no skew.
bool deskew(CameraModel& cam, cv::Mat& image, cv::Mat& mask) {
  const double s = cam.K(0, 1), fy = cam.K(1, 1);
  if (std::abs(s) <= 1e-9 * cam.K(0, 0)) return false;
  const double v_mid = 0.5 * (cam.height - 1), k = s / fy;
  // dst(u', v) = src(u' + k (v - v_mid), v): the inverse map, as warpAffine takes with WARP_INVERSE_MAP.
  const cv::Matx23d inverse(1, k, -k * v_mid, 0, 1, 0);
  cv::warpAffine(image, image, inverse, image.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  if (!mask.empty()) {
    cv::warpAffine(mask, mask, inverse, mask.size(), cv::INTER_NEAREST | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  }
  cam.K(0, 2) -= k * (cam.K(1, 2) - v_mid);
  cam.K(0, 1) = 0;
  return true;
}

// The object's box from its silhouettes (engine/silhouette/object_extent.hpp): each view's
// ready-made mask, or its image segmented as the model would (a view that shows nothing is left
// out). nullopt where that finds no object.
std::optional<ObjectExtent> extent_from_silhouettes(const std::vector<View>& views, const std::vector<CameraModel>& cams) {
  std::vector<cv::Mat> masks(views.size());
  for_each_index_in_parallel(views.size(), [&](size_t i) {
    if (!views[i].mask.empty()) {
      masks[i] = views[i].mask;
      return;
    }
    try {
      masks[i] = extract_silhouette(views[i].image, SilhouetteSettings{}, "view " + std::to_string(i)).mask;
    } catch (const PipelineError&) {
      // no object in this view: it says nothing about where the object is
    }
  });
  return object_extent(views, cams, masks);
}

// Whether the scene (the point nearest every view's line through its image's middle) lies behind
// most of the cameras as decomposed: a projection list whose world is mirrored (the Oxford
// dinosaur's: its P have det < 0 with the object at w > 0) has no decomposition with positive
// focal lengths, a rotation and the scene in front.
bool scene_behind_most_views(const std::vector<SourceView>& views) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> centre(views.size()), dir(views.size());
  for (size_t i = 0; i < views.size(); ++i) {
    const SourceView& v = views[i];
    cv::Size size(v.width, v.height);
    if (size.width <= 0) size = read_image_file(v.image, cv::IMREAD_UNCHANGED, "view " + v.name).size();
    const Eigen::Vector3d middle(0.5 * (size.width - 1), 0.5 * (size.height - 1), 1.0);
    centre[i] = -v.R.transpose() * v.t;
    dir[i] = (v.R.transpose() * v.K.inverse() * middle).normalized();
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - dir[i] * dir[i].transpose();
    A += P;
    b += P * centre[i];
  }
  if (views.size() < 2 || std::abs(A.determinant()) < 1e-12) return false;  // parallel lines: no scene point
  const Eigen::Vector3d scene = A.ldlt().solve(b);
  size_t behind = 0;
  for (size_t i = 0; i < views.size(); ++i) behind += (views[i].R * scene + views[i].t).z() < 0;
  return 2 * behind > views.size();
}

// The same cameras for the world mirrored in its z (X' = diag(1, 1, -1) X): each P = K [R | t]
// becomes P diag(1, 1, -1, 1), decomposed again.
std::vector<SourceView> mirrored_in_z(const std::vector<SourceView>& views) {
  std::vector<SourceView> out;
  for (const SourceView& v : views) {
    Eigen::Matrix<double, 3, 4> P;
    P << v.K * v.R, v.K * v.t;
    P.col(2) *= -1;
    SourceView m = decompose_projection(P, "view " + v.name);
    m.name = v.name;
    m.image = v.image;
    m.dist = v.dist;
    m.width = v.width;
    m.height = v.height;
    out.push_back(m);
  }
  return out;
}

// The views left out, under truth/ of the capture being written in `tmp` (modelling never reads it).
void write_held_out(const fs::path& tmp, const std::vector<View>& held, const std::vector<std::string>& held_names,
                    const std::vector<CameraModel>& held_cams) {
  if (held.empty()) return;
  fs::create_directories(tmp / "truth" / "held_out");
  json j;
  j["format"] = "held-out/1";
  j["views"] = json::array();
  for (size_t i = 0; i < held.size(); ++i) {
    const std::string stem = stem_of(held_names[i]);
    json vj;
    vj["name"] = held_names[i];
    vj["image"] = "truth/held_out/" + stem + ".png";
    vj["camera"] = camera_json(held_cams[i]);
    vj["camera_from_world"] = pose_json(held[i].camera_from_world);
    write_png_file(tmp / "truth" / "held_out" / (stem + ".png"), held[i].image);
    if (!held[i].mask.empty()) {
      vj["mask"] = "truth/held_out/" + stem + "_mask.png";
      write_png_file(tmp / "truth" / "held_out" / (stem + "_mask.png"), held[i].mask);
    }
    j["views"].push_back(vj);
  }
  write_file_atomically(tmp / "truth" / "held_out.json", j.dump(2) + "\n");
}

}  // namespace

ImportReport import_multiview(const std::vector<SourceView>& given, const ImportSettings& s, const fs::path& out) {
  const bool mirror = scene_behind_most_views(given);
  const std::vector<SourceView> sources = mirror ? mirrored_in_z(given) : given;
  if (!(s.scale > 0) || !std::isfinite(s.scale)) throw InputError("ImportSettings::scale", "must be a positive number");
  ImportReport report;
  std::vector<SourceView> taken;
  for (const SourceView& src : sources)
    if (named_in(src.name, s.leave_out) || s.only.empty() || named_in(src.name, s.only)) taken.push_back(src);
  const Eigen::Matrix3d M = s.up == "auto" ? rotation_to_up(up_from_cameras(taken)) : up_rotation(s.up);  // capture = scale * M * source
  report.up_in_source = M.row(2).transpose();
  report.scale = s.scale;
  report.mirrored = mirror;
  Capture c;
  c.outside_image = s.outside;
  std::vector<View> held;
  std::vector<std::string> held_names;
  std::vector<CameraModel> cams, held_cams;
  for (const SourceView& src : sources) {
    const bool leave_out = named_in(src.name, s.leave_out);
    if (!leave_out && !s.only.empty() && !named_in(src.name, s.only)) continue;
    View v;
    v.image = read_image_file(src.image, cv::IMREAD_COLOR, "view " + src.name);
    CameraModel cam;
    cam.width = v.image.cols;
    cam.height = v.image.rows;
    cam.K = src.K;
    cam.dist = src.dist;
    if (src.width > 0 && (src.width != cam.width || src.height != cam.height))
      throw InputError(src.image.string(), "is " + std::to_string(cam.width) + " x " + std::to_string(cam.height) +
                                               " px, the source's camera " + std::to_string(src.width) + " x " +
                                               std::to_string(src.height));
    // x_cam_mm = scale (R X + t) = R M^T X_mm + scale t.
    v.camera_from_world = make_pose(src.R * M.transpose(), s.scale * src.t);
    if (!s.masks.empty()) {
      const fs::path m = image_beside(s.masks, stem_of(src.name));
      if (m.empty()) throw InputError((s.masks / src.name).string(), "no mask for this view in the masks folder");
      v.mask = read_image_file(m, cv::IMREAD_GRAYSCALE, "mask of view " + src.name);
      if (v.mask.size() != v.image.size()) throw InputError(m.string(), "the mask's size is not the image's");
      cv::threshold(v.mask, v.mask, 127, 255, cv::THRESH_BINARY);
    }
    if (deskew(cam, v.image, v.mask)) ++report.deskewed;
    if (leave_out) {
      held.push_back(std::move(v));
      held_cams.push_back(cam);
      held_names.push_back(src.name);
    } else {
      v.camera = cam;
      cams.push_back(cam);
      c.views.push_back(std::move(v));
    }
  }
  for (const std::string& n : s.leave_out)
    if (!named_in(n, held_names)) throw InputError("ImportSettings::leave_out", "no view named " + n);
  for (const std::string& n : s.only) {
    bool found = false;
    for (const SourceView& src : sources) found = found || named_in(src.name, {n});
    if (!found) throw InputError(s.only_from, "names view '" + n + "', which the source does not have");
  }
  if (c.views.empty()) throw InputError("views", "no views to import (check the views taken and those left out)");
  // One camera block when every view shares it.
  c.camera = cams.front();
  bool shared = true;
  for (const auto& k : cams)
    shared = shared && k.K == c.camera.K && k.dist == c.camera.dist && k.width == c.camera.width &&
             k.height == c.camera.height;
  if (shared)
    for (auto& v : c.views) v.camera.reset();
  if (s.box) {
    c.workspace = *s.box;
    report.workspace_from = "given";
  } else if (const auto extent = extent_from_silhouettes(c.views, cams)) {
    c.workspace = extent->box;
    report.workspace_from = "the object's silhouettes in " + std::to_string(extent->views_used) + " views";
  } else {
    c.workspace = common_field_of_view(c.views, cams, s.fov_fraction);
    report.workspace_from = "the views' common field of view";
  }
  if (s.auto_scale && !s.box) {
    // Everything scales about the world origin: the poses' translations and the box with them.
    const double side = (c.workspace.max - c.workspace.min).maxCoeff();
    if (!(side > 0) || !std::isfinite(side)) throw InputError("--scale", "the workspace found has no size: give --scale");
    const double k = ImportSettings::kAutoWorkspaceMm / side;
    auto rescale = [k](View& v) { v.camera_from_world.topRightCorner<3, 1>() *= k; };
    for (View& v : c.views) rescale(v);
    for (View& v : held) rescale(v);
    c.workspace = Workspace{k * c.workspace.min, k * c.workspace.max};
    report.scale = s.scale * k;
  }
  for (const auto& v : c.views) report.masks += !v.mask.empty();
  report.views = int(c.views.size());
  report.held_out = int(held.size());
  report.workspace = c.workspace;
  for (size_t i = 0; i < c.views.size(); ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "views/%02zu.png", i);
    c.views[i].image_file = buf;
    std::snprintf(buf, sizeof buf, "masks/%02zu.png", i);
    c.views[i].mask_file = buf;
  }
  write_capture(c, out, [&](const fs::path& tmp) { write_held_out(tmp, held, held_names, held_cams); });
  return report;
}

std::vector<View> read_held_out_views(const fs::path& folder, std::vector<std::string>* names) {
  std::vector<View> out;
  const fs::path file = folder / "truth" / "held_out.json";
  if (!fs::exists(file)) return out;
  const json j = read_json_file(file.string(), "");
  const json& views = require(j, "views", file.string());
  for (size_t i = 0; i < views.size(); ++i) {
    const std::string path = file.string() + ": views[" + std::to_string(i) + "]";
    View v;
    v.image_file = text(require(views[i], "image", path), path + ".image");
    v.camera = read_camera(require(views[i], "camera", path), path + ".camera");
    v.camera_from_world = rigid_pose(require(views[i], "camera_from_world", path), path + ".camera_from_world");
    v.image = read_image_file(resolve_in_capture(folder, v.image_file, path + ".image"), cv::IMREAD_COLOR,
                              path + ".image");
    if (views[i].contains("mask")) {
      v.mask_file = text(views[i]["mask"], path + ".mask");
      v.mask = read_image_file(resolve_in_capture(folder, v.mask_file, path + ".mask"), cv::IMREAD_GRAYSCALE,
                               path + ".mask");
    }
    if (names) names->push_back(views[i].contains("name") ? text(views[i]["name"], path + ".name") : v.image_file);
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace beamgrasp::io
