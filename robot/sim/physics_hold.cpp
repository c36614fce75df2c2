#include "robot/sim/physics_hold.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>
#include <spdlog/spdlog.h>

#include "base/error.hpp"

namespace beamgrasp::sim {

namespace {

// MuJoCo works in metres, kilograms and seconds; the rest of the project in millimetres.
constexpr double kM = 1e-3;
constexpr int kPadGrid = 6;  // spheres along each side of a jaw pad

std::string pos_attr(const Eigen::Vector3d& p_mm) {
  std::ostringstream s;
  s.precision(9);
  s << p_mm.x() * kM << " " << p_mm.y() * kM << " " << p_mm.z() * kM;
  return s.str();
}

std::string quat_attr(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  std::ostringstream s;
  s.precision(12);
  s << q.w() << " " << q.x() << " " << q.y() << " " << q.z();
  return s.str();
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Loads MJCF text through MuJoCo's virtual file system (nothing is written to disk).
ModelPtr load_mjcf(const std::string& xml) {
  // MuJoCo's warnings (contact buffer full and the like) go to the debug log, not the terminal. The
  // handler is a process-wide global: set once, not on every load, since eval loads scenes on
  // several threads at a time.
  static std::once_flag warnings_routed;
  std::call_once(warnings_routed, [] { mju_user_warning = [](const char* msg) { spdlog::debug("mujoco: {}", msg); }; });
  // mjVFS is about 2 MB (its file table): on the heap, not a thread's stack.
  const auto vfs_owner = std::make_unique<mjVFS>();
  mjVFS& vfs = *vfs_owner;
  mj_defaultVFS(&vfs);
  const char* name = "scene.xml";
  if (mj_makeEmptyFileVFS(&vfs, name, int(xml.size())) != 0) throw PipelineError("physics: MuJoCo's file system is full");
  const int i = mj_findFileVFS(&vfs, name);
  std::memcpy(vfs.filedata[i], xml.data(), xml.size());
  char error[1000] = "";
  ModelPtr m(mj_loadXML(name, &vfs, error, sizeof error));
  mj_deleteVFS(&vfs);
  if (!m) throw PipelineError(std::string("physics: MuJoCo refused the scene: ") + error);
  return m;
}

std::string part_assets(const std::vector<ConvexPart>& parts) {
  std::ostringstream s;
  s.precision(9);
  for (size_t k = 0; k < parts.size(); ++k) {
    s << "<mesh name=\"part" << k << "\" vertex=\"";
    for (const auto& v : parts[k]) s << v.x() * kM << " " << v.y() * kM << " " << v.z() * kM << " ";
    s << "\"/>\n";
  }
  return s.str();
}

}  // namespace

double physics_part_volume(const ConvexPart& part) {
  const std::string xml = "<mujoco><compiler exactmeshinertia=\"true\"/><asset>" + part_assets({part}) +
                          "</asset><worldbody><body><freejoint/><geom type=\"mesh\" mesh=\"part0\" density=\"1000\"/>"
                          "</body></worldbody></mujoco>";
  const ModelPtr m = load_mjcf(xml);
  return m->body_mass[1] / 1000.0 / (kM * kM * kM);
}

PhysicsHold judge_hold_with_physics(const SimObject& object, const Pose& world_from_object, const Pose& world_from_tool,
                                    const Gripper& g, const PhysicsHoldSettings& s) {
  // 1. The scene. Collision groups: object 3 (meets table and jaws), table 1, jaws 2 (the jaws
  // never meet the table: the arm's motion checks keep them above it).
  const double open = g.max_opening;
  std::ostringstream x;
  x.precision(9);
  x << "<mujoco><compiler angle=\"radian\" exactmeshinertia=\"true\"/>\n"
    << "<size nconmax=\"500\" njmax=\"2000\"/>\n"
    << "<option timestep=\"" << s.timestep_s << "\" gravity=\"0 0 -9.81\" "
    << "cone=\"elliptic\" impratio=\"10\" noslip_iterations=\"" << s.noslip_iterations << "\"/>\n"
    << "<default><geom friction=\"" << s.friction << " 0.005 0.0001\" "
    << "condim=\"4\" solref=\"0.002 1\"/></default>\n"
    << "<asset>" << part_assets(object.parts) << "</asset>\n<worldbody>\n"
    << "<geom name=\"table\" type=\"plane\" size=\"1 1 0.01\" contype=\"1\" conaffinity=\"1\"/>\n"
    << "<body name=\"object\" pos=\"" << pos_attr(world_from_object.topRightCorner<3, 1>()) << "\" quat=\""
    << quat_attr(world_from_object.topLeftCorner<3, 3>()) << "\"><freejoint name=\"free\"/>\n";
  for (size_t k = 0; k < object.parts.size(); ++k)
    x << "<geom type=\"mesh\" mesh=\"part" << k << "\" density=\"" << s.density_kg_m3
      << "\" contype=\"3\" conaffinity=\"3\"/>\n";
  // The hand moves along world axes by three slide joints whose motion is prescribed step by step
  // (position and velocity): a teleported mocap body would give the contacts no velocity, and the
  // jaws' friction would not carry the object up.
  const Eigen::Matrix3d hand_r = world_from_tool.topLeftCorner<3, 3>();
  x << "</body>\n<body name=\"hand\" pos=\"" << pos_attr(world_from_tool.topRightCorner<3, 1>()) << "\" quat=\""
    << quat_attr(hand_r) << "\">\n";
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d axis = hand_r.transpose().col(k);  // world axis k in the hand's frame
    x << "<joint name=\"h" << k << "\" type=\"slide\" axis=\"" << axis.x() << " " << axis.y() << " " << axis.z() << "\"/>\n";
  }
  x << "<geom type=\"box\" pos=\"0 0 " << -(g.finger_length + 20) * kM << "\" size=\"0.005 0.005 0.005\" mass=\"5\" "
    << "contype=\"0\" conaffinity=\"0\"/>\n";
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? -1.0 : 1.0;  // jaw 0 at -y closes along +y
    const Eigen::Vector3d centre(0, sign * (open / 2 + g.finger_thickness / 2), -g.finger_length / 2);
    x << "<body name=\"jaw" << side << "\"><joint name=\"j" << side << "\" type=\"slide\" axis=\"0 " << -sign
      << " 0\" range=\"0 " << open / 2 * kM << "\" limited=\"true\" damping=\"20\"/>\n"
      << "<geom type=\"box\" pos=\"" << pos_attr(centre) << "\" size=\"" << g.jaw_width / 2 * kM << " "
      << g.finger_thickness / 2 * kM << " " << g.finger_length / 2 * kM
      << "\" mass=\"0.5\" contype=\"0\" conaffinity=\"0\"/>\n";
    // The pad's face as a grid of small spheres: MuJoCo's convex-mesh collider gives one contact
    // a geom pair, and a flat pad on a flat face needs a spread of them to resist the object's turning.
    const double r = 1.0, face = sign * open / 2;  // mm; the spheres' surfaces lie on the pad's face
    for (int i = 0; i < kPadGrid; ++i)
      for (int k = 0; k < kPadGrid; ++k) {
        const Eigen::Vector3d c((i / double(kPadGrid - 1) - 0.5) * (g.jaw_width - 2 * r), face + sign * r,
                                -r - (g.jaw_length - 2 * r) * k / double(kPadGrid - 1));
        x << "<geom type=\"sphere\" size=\"" << r * kM << "\" pos=\"" << pos_attr(c)
          << "\" mass=\"0.001\" contype=\"2\" conaffinity=\"2\"/>\n";
      }
    x << "</body>\n";
  }
  // Each jaw pressed by its own force-limited drive: both close at the same pace, the first to
  // touch pushes the object until the other meets it, as the coupled jaws of a real gripper do
  // (a soft equality coupling gave way under the grip force).
  x << "</body>\n</worldbody>\n<actuator>";
  for (int side = 0; side < 2; ++side)
    x << "<position joint=\"j" << side << "\" kp=\"20000\" forcelimited=\"true\" forcerange=\"" << -s.grip_force_n << " "
      << s.grip_force_n << "\"/>";
  x << "</actuator>\n</mujoco>\n";
  const ModelPtr m = load_mjcf(x.str());
  const DataPtr d(mj_makeData(m.get()));
  mjModel* M = m.get();
  mjData* D = d.get();
  const int object_body = mj_name2id(M, mjOBJ_BODY, "object");
  const int jaw_body[2] = {mj_name2id(M, mjOBJ_BODY, "jaw0"), mj_name2id(M, mjOBJ_BODY, "jaw1")};
  const int j0 = M->jnt_qposadr[mj_name2id(M, mjOBJ_JOINT, "j0")];
  const int j0v = M->jnt_dofadr[mj_name2id(M, mjOBJ_JOINT, "j0")];
  const int j1 = M->jnt_qposadr[mj_name2id(M, mjOBJ_JOINT, "j1")];
  const int j1v = M->jnt_dofadr[mj_name2id(M, mjOBJ_JOINT, "j1")];
  std::vector<mjtNum> pinned(D->qpos, D->qpos + 7);
  auto object_pos = [&]() -> Eigen::Vector3d { return Eigen::Vector3d(D->xpos[3 * object_body], D->xpos[3 * object_body + 1], D->xpos[3 * object_body + 2]) / kM; };
  auto touching = [&] {
    for (int c = 0; c < D->ncon; ++c) {
      const int b1 = M->geom_bodyid[D->contact[c].geom1], b2 = M->geom_bodyid[D->contact[c].geom2];
      const bool jaw1 = b1 == jaw_body[0] || b1 == jaw_body[1], jaw2 = b2 == jaw_body[0] || b2 == jaw_body[1];
      if ((jaw1 && b2 == object_body) || (jaw2 && b1 == object_body)) return true;
    }
    return false;
  };
  const Eigen::Vector3d hand0 = world_from_tool.topRightCorner<3, 1>() * kM;
  int hq[3], hv[3];
  for (int k = 0; k < 3; ++k) {
    const int j = mj_name2id(M, mjOBJ_JOINT, ("h" + std::to_string(k)).c_str());
    hq[k] = M->jnt_qposadr[j];
    hv[k] = M->jnt_dofadr[j];
  }
  // The hand at p (m, world), moving at v (m/s): set before each step.
  Eigen::Vector3d hand_offset = Eigen::Vector3d::Zero();
  auto set_hand = [&](const Eigen::Vector3d& p_m, const Eigen::Vector3d& v = Eigen::Vector3d::Zero()) {
    hand_offset = p_m - hand0;
    for (int k = 0; k < 3; ++k) {
      D->qpos[hq[k]] = hand_offset[k];
      D->qvel[hv[k]] = v[k];
    }
  };
  auto hand_pos = [&]() -> Eigen::Vector3d { return (hand0 + hand_offset) / kM; };
  // The hand and jaws carry their own weight (the arm holds them): without this, gravity would
  // pull them down within each step and the prescribed hand motion would put them back unseen by
  // the contacts, which then creep (a few mm/s) as if the jaws slid down the object.
  for (int b : {mj_name2id(M, mjOBJ_BODY, "hand"), jaw_body[0], jaw_body[1]})
    D->xfrc_applied[6 * b + 2] = M->body_mass[b] * 9.81;
  PhysicsHold out;

  // 2. Close, force-limited, toward fully closed. The object stays where it stands (a propped pose
  // on its prop) until a jaw first touches it; from then on only contacts hold it.
  D->ctrl[0] = D->ctrl[1] = open / 2 * kM;
  mj_forward(M, D);
  double still = 0, t = 0;
  for (; t < 1.5; t += s.timestep_s) {
    set_hand(hand0);
    mj_step(M, D);
    if (!out.touched) {
      if (touching()) {
        out.touched = true;
      } else {
        for (int k = 0; k < 7; ++k) D->qpos[k] = pinned[size_t(k)];
        for (int k = 0; k < 6; ++k) D->qvel[k] = 0;
      }
    }
    still = std::abs(D->qvel[j0v]) < 1e-3 && std::abs(D->qvel[j1v]) < 1e-3 ? still + s.timestep_s : 0;
    if (out.touched && still > 0.05 && t > 0.1) break;
  }
  out.width_mm = open - (D->qpos[j0] + D->qpos[j1]) / kM;
  if (!out.touched || out.width_mm < 0.5) {
    out.detail = out.touched ? "the jaws closed fully: the object slipped out" : "the jaws closed on nothing";
    return out;
  }
  // 3. Settle, then the object's place in the jaws.
  for (double u = 0; u < 0.2; u += s.timestep_s) {
    set_hand(hand0);
    mj_step(M, D);
  }
  const Eigen::Vector3d start = object_pos();
  auto in_hand = [&]() -> Eigen::Vector3d {
    return Eigen::Vector3d(object_pos() - hand_pos());
  };
  const Eigen::Vector3d rel0 = in_hand();
  // 4. Lift (smooth), hold, shake sideways.
  for (double u = 0; u < s.lift_s; u += s.timestep_s) {
    const double f = u / s.lift_s, smooth = f * f * (3 - 2 * f);
    const double rate = 6 * f * (1 - f) / s.lift_s;
    set_hand(hand0 + Eigen::Vector3d(0, 0, smooth * s.lift_mm * kM), Eigen::Vector3d(0, 0, rate * s.lift_mm * kM));
    mj_step(M, D);
  }
  const double after_lift = (in_hand() - rel0).norm();
  const Eigen::Vector3d top = hand0 + Eigen::Vector3d(0, 0, s.lift_mm * kM);
  for (double u = 0; u < s.hold_s; u += s.timestep_s) {
    set_hand(top);
    mj_step(M, D);
  }
  const double after_hold = (in_hand() - rel0).norm();
  const double w = 2 * std::numbers::pi * s.shake_hz;
  for (double u = 0; u < s.shake_s; u += s.timestep_s) {
    const double a = s.shake_mm * kM * std::sin(w * u);
    const double v = s.shake_mm * kM * w * std::cos(w * u);
    set_hand(top + Eigen::Vector3d(a, a, 0), Eigen::Vector3d(v, v, 0));
    mj_step(M, D);
  }
  for (double u = 0; u < 0.2; u += s.timestep_s) {
    set_hand(top);
    mj_step(M, D);
  }
  // 5. The verdict.
  out.rise_mm = object_pos().z() - start.z();
  out.slip_mm = (in_hand() - rel0).norm();
  // Held: the object rose with the jaws and is still between them. It may have turned in them (a
  // cylinder across its diameter swings about the closing line): that is reported, not a drop.
  out.touching_at_end = touching();
  out.width_at_end_mm = open - (D->qpos[j0] + D->qpos[j1]) / kM;
  out.held = out.rise_mm > 0.8 * s.lift_mm && out.touching_at_end && out.slip_mm < s.slip_limit_mm;
  char b[240];
  std::snprintf(b, sizeof b,
                "the object rose %.1f mm of %.0f and moved %.1f mm in the jaws (%.1f lifted, %.1f held, then shaken; "
                "closed to %.1f mm)",
                out.rise_mm, s.lift_mm, out.slip_mm, after_lift, after_hold, out.width_mm);
  out.detail = out.held ? std::string("held: ") + b : std::string("dropped: ") + b;
  return out;
}

}  // namespace beamgrasp::sim
