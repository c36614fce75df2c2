#include "robot/sim/household_set.hpp"

#include <cmath>
#include <numbers>

namespace beamgrasp::sim {

namespace {

using std::numbers::pi;

// A drink can, 50 mm across and 66 mm tall, its rims bevelled.
SimObject can() {
  Builder b("can");
  b.add(revolve({{23.5, 0}, {25, 1.5}, {25, 64.5}, {23.5, 66}}));
  return b.o;
}

// A 44 mm bottle, 95 mm tall: body, shoulder, neck and cap.
SimObject bottle() {
  Builder b("bottle");
  b.add(revolve({{20.5, 0}, {22, 2}, {22, 58}, {18, 67}, {11, 76}, {10, 84}, {11.5, 85}, {11.5, 94}, {10.5, 95}}));
  return b.o;
}

// A 46 mm mug, 52 mm tall (solid: the camera sees no cavity from the side, and from above the laser
// would), with a handle of three bars on +x, sunk 0.5 mm into the body and each other.
SimObject mug() {
  Builder b("mug");
  b.add(revolve({{22, 0}, {23, 1.5}, {23, 50.5}, {22, 52}}));
  const double in = 22.0, out = 38.0, half_y = 5.0;
  b.add(prism(rectangle(out - in, 2 * half_y, (in + out) / 2, 0), 36, 44));
  b.add(prism(rectangle(out - in, 2 * half_y, (in + out) / 2, 0), 10, 18));
  b.add(prism(rectangle(6, 2 * half_y, out - 3, 0), 17.5, 36.5));
  return b.o;
}

// A carton 48 x 84 x 30.2 mm: in a random pose any face may be down, and the 30.2 mm thickness is
// the box that the hull modelled 4 mm too thick.
SimObject carton() {
  Builder b("carton");
  b.add(prism(rectangle(48, 84), 0, 30.2));
  return b.o;
}

// A soap bar 58 x 38 x 22 mm with rounded corners and bevelled top and bottom edges.
SimObject soap() {
  std::vector<std::vector<Eigen::Vector3d>> rings;
  const struct { double sx, sy, r, z; } steps[] = {{52, 32, 7, 0}, {58, 38, 10, 3.5}, {58, 38, 10, 18.5}, {52, 32, 7, 22}};
  for (const auto& s : steps) {
    std::vector<Eigen::Vector3d> ring;
    for (const auto& p : rounded_rectangle(s.sx, s.sy, s.r)) ring.emplace_back(p.x(), p.y(), s.z);
    rings.push_back(std::move(ring));
  }
  Builder b("soap");
  b.add(loft(rings));
  return b.o;
}

// A bar of the given width from p0 to p1, as a counter-clockwise rectangle.
Polygon bar(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, double width) {
  const Eigen::Vector2d d = (p1 - p0).normalized(), n(-d.y(), d.x());
  const Eigen::Vector2d h = n * (width / 2);
  return {p0 - h, p1 - h, p1 + h, p0 + h};
}

// A flat ring (a handle's eye) of sectors, centred at (cx, cy), between z0 and z1.
void add_eye(Builder& b, double cx, double cy, double ri, double ro, double z0, double z1, int n = 24) {
  for (int i = 0; i < n; ++i) {
    const double a = 2 * pi * i / n, c = 2 * pi * (i + 1) / n;
    const Polygon sector{{cx + ri * std::cos(a), cy + ri * std::sin(a)}, {cx + ro * std::cos(a), cy + ro * std::sin(a)},
                         {cx + ro * std::cos(c), cy + ro * std::sin(c)}, {cx + ri * std::cos(c), cy + ri * std::sin(c)}};
    b.add(prism(sector, z0, z1));
  }
}

// Scissors lying flat, 95 mm long: closed blades 5 mm thick tapering to the tip, two eyes 8.6 mm
// thick (the thickest part), and the shanks between them.
SimObject scissors() {
  Builder b("scissors");
  b.add(prism({{-6, -7}, {62, -1.5}, {62, 1.5}, {-6, 7}}, 0, 5));
  for (double side : {-1.0, 1.0}) {
    b.add(prism(bar({-4, 3 * side}, {-17, 11 * side}, 7), 0, 7));
    add_eye(b, -23, 14 * side, 6.5, 11, 0, 8.6);
  }
  return b.o;
}

// A wrench lying flat: an 80 x 14 mm bar 6 mm thick between two round heads 26 mm across, 7 mm thick.
SimObject wrench() {
  Builder b("wrench");
  b.add(prism(rectangle(80, 14), 0, 6));
  b.add(prism(regular(32, 13, 0), 0, 7, make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-40, 0, 0))));
  b.add(prism(regular(32, 13, 0), 0, 7, make_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(40, 0, 0))));
  return b.o;
}

// A banana: a tube along an 80-degree arc of radius 60 mm, 32 mm thick in the middle and 12 mm at
// the ends, lying on the table.
SimObject banana() {
  std::vector<std::vector<Eigen::Vector3d>> rings;
  const int steps = 16, around = 24;
  const double R = 60, half_angle = 40 * pi / 180, thickest = 16;
  for (int s = 0; s <= steps; ++s) {
    const double t = double(s) / steps, a = -half_angle + 2 * half_angle * t;
    const double r = 6 + (thickest - 6) * std::sin(pi * t);
    const Eigen::Vector3d radial(std::sin(a), std::cos(a), 0), up(0, 0, 1);
    const Eigen::Vector3d centre = R * radial - Eigen::Vector3d(0, R * std::cos(half_angle) / 2 + R / 2, 0) +
                                   Eigen::Vector3d(0, 0, thickest);
    std::vector<Eigen::Vector3d> ring;
    for (int i = 0; i < around; ++i) {
      const double phi = 2 * pi * i / around;
      ring.push_back(centre + r * (std::cos(phi) * radial + std::sin(phi) * up));
    }
    rings.push_back(std::move(ring));
  }
  Builder b("banana");
  b.add(loft(rings));
  return b.o;
}

// A cordless drill standing on its battery: a 40 x 48 x 14 mm battery, a 22 x 28 mm handle, and a
// 36 mm motor body along x with a chuck, 89 mm tall in all.
SimObject drill() {
  Builder b("drill");
  b.add(prism(rounded_rectangle(48, 40, 5), 0, 14));
  b.add(prism(rounded_rectangle(22, 28, 6), 13.5, 56));
  Eigen::Matrix3d along_x;
  along_x = Eigen::AngleAxisd(pi / 2, Eigen::Vector3d::UnitY());  // the revolve's z becomes x
  const Loft body = revolve({{14, -22}, {18, -18}, {18, 40}, {13, 47}, {8, 48}, {8, 60}, {6.5, 62}}, 32);
  Builder placed("body");
  const Pose where = make_pose(along_x, Eigen::Vector3d(0, 0, 71));
  Loft moved;
  moved.mesh = transformed(body.mesh, where);
  for (const ConvexPart& p : body.parts) {
    ConvexPart q;
    for (const auto& v : p) q.push_back(transform_point(where, v));
    moved.parts.push_back(std::move(q));
  }
  b.add(moved);
  return b.o;
}

}  // namespace

std::vector<std::string> household_set_names() {
  return {"can", "bottle", "mug", "carton", "soap", "scissors", "wrench", "banana", "drill"};
}

std::optional<SimObject> household_object(const std::string& name) {
  if (name == "can") return can();
  if (name == "bottle") return bottle();
  if (name == "mug") return mug();
  if (name == "carton") return carton();
  if (name == "soap") return soap();
  if (name == "scissors") return scissors();
  if (name == "wrench") return wrench();
  if (name == "banana") return banana();
  if (name == "drill") return drill();
  return std::nullopt;
}

}  // namespace beamgrasp::sim
