#include "robot/sim/physics_hold.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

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

std::string part_assets(const std::vector<ConvexPart>& parts, const std::string& prefix = "part") {
  std::ostringstream s;
  s.precision(9);
  for (size_t k = 0; k < parts.size(); ++k) {
    s << "<mesh name=\"" << prefix << k << "\" vertex=\"";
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

namespace {

// The bodies' meshes, and the bodies themselves (object0, object1, ...: each a free body of its
// convex parts), as MJCF. Collision groups: objects 3 (meet the table, the jaws and each other).
std::string body_assets(const std::vector<PhysicsBody>& bodies) {
  std::string out;
  for (size_t b = 0; b < bodies.size(); ++b) out += part_assets(bodies[b].object->parts, "o" + std::to_string(b) + "p");
  return out;
}

std::string body_elements(const std::vector<PhysicsBody>& bodies, double density) {
  std::ostringstream x;
  x.precision(9);
  for (size_t b = 0; b < bodies.size(); ++b) {
    x << "<body name=\"object" << b << "\" pos=\"" << pos_attr(bodies[b].world_from_object.topRightCorner<3, 1>())
      << "\" quat=\"" << quat_attr(bodies[b].world_from_object.topLeftCorner<3, 3>()) << "\"><freejoint/>\n";
    for (size_t k = 0; k < bodies[b].object->parts.size(); ++k)
      x << "<geom type=\"mesh\" mesh=\"o" << b << "p" << k << "\" density=\"" << density
        << "\" contype=\"3\" conaffinity=\"3\"/>\n";
    x << "</body>\n";
  }
  return x.str();
}

// MuJoCo 2.2 holds contacts and constraint rows in buffers fixed when the model loads, and a full
// buffer drops contacts without failing: a ring of 64 parts beside a gear and a bracket (341 parts
// in all) filled 500, the jaws then closed "on nothing" and every pick of that scene was judged a
// slip. The rows' matrix is njmax squared doubles (1.7 GB at 12,000 rows), so the buffers are not
// set huge: they start from the parts (about 2 contacts a part at rest, seen: 651 for those 341;
// 4 rows a contact, elliptic of condim 4) and a judgment whose buffer filled is run again with
// twice the room (judged_with_room).
int contact_buffer(const std::vector<PhysicsBody>& bodies) {
  size_t parts = 0;
  for (const PhysicsBody& b : bodies) parts += b.object->parts.size();
  return std::max(500, int(100 + 2 * parts + 2 * kPadGrid * kPadGrid));
}

std::string scene_header(const PhysicsHoldSettings& s, int ncon) {
  std::ostringstream x;
  x.precision(9);
  x << "<mujoco><compiler angle=\"radian\" exactmeshinertia=\"true\"/>\n"
    << "<size nconmax=\"" << ncon << "\" njmax=\"" << 4 * ncon << "\"/>\n"
    << "<option timestep=\"" << s.timestep_s << "\" gravity=\"0 0 -9.81\" "
    << "cone=\"elliptic\" impratio=\"10\" noslip_iterations=\"" << s.noslip_iterations << "\"/>\n"
    << "<default><geom friction=\"" << s.friction << " 0.005 0.0001\" "
    << "condim=\"4\" solref=\"0.002 1\"/></default>\n";
  return x.str();
}

// The scene as MJCF text. Collision groups: objects 3 (meet table, jaws and each other), table 1,
// jaws 2 (the jaws never meet the table: the arm's motion checks keep them above it).
std::string hold_scene(const std::vector<PhysicsBody>& bodies, const Pose& world_from_tool, const Gripper& g,
                       const PhysicsHoldSettings& s, int ncon) {
  const double open = g.max_opening;
  std::ostringstream x;
  x.precision(9);
  x << scene_header(s, ncon) << "<asset>" << body_assets(bodies) << "</asset>\n<worldbody>\n"
    << "<geom name=\"table\" type=\"plane\" size=\"1 1 0.01\" contype=\"1\" conaffinity=\"1\"/>\n"
    << body_elements(bodies, s.density_kg_m3);
  // The hand moves along world axes by three slide joints whose motion is prescribed step by step
  // (position and velocity): a teleported mocap body would give the contacts no velocity, and the
  // jaws' friction would not carry the object up.
  const Eigen::Matrix3d hand_r = world_from_tool.topLeftCorner<3, 3>();
  x << "<body name=\"hand\" pos=\"" << pos_attr(world_from_tool.topRightCorner<3, 1>()) << "\" quat=\""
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
  return x.str();
}

// The loaded scene, stepped with the hand where the test puts it: the hand's motion prescribed,
// the jaws force-limited, the object free.
class HoldScene {
 public:
  HoldScene(const std::string& mjcf, size_t bodies, const Pose& world_from_tool, double open_mm)
      : model_(load_mjcf(mjcf)), data_(mj_makeData(model_.get())), M(model_.get()), D(data_.get()), open_(open_mm),
        hand0_(world_from_tool.topRightCorner<3, 1>() * kM) {
    for (size_t b = 0; b < bodies; ++b) object_body_.push_back(mj_name2id(M, mjOBJ_BODY, ("object" + std::to_string(b)).c_str()));
    jaw_body_[0] = mj_name2id(M, mjOBJ_BODY, "jaw0");
    jaw_body_[1] = mj_name2id(M, mjOBJ_BODY, "jaw1");
    j0_ = M->jnt_qposadr[mj_name2id(M, mjOBJ_JOINT, "j0")];
    j0v_ = M->jnt_dofadr[mj_name2id(M, mjOBJ_JOINT, "j0")];
    j1_ = M->jnt_qposadr[mj_name2id(M, mjOBJ_JOINT, "j1")];
    j1v_ = M->jnt_dofadr[mj_name2id(M, mjOBJ_JOINT, "j1")];
    pinned_.assign(D->qpos, D->qpos + 7 * long(bodies));  // the objects' free joints come first
    for (int k = 0; k < 3; ++k) {
      const int j = mj_name2id(M, mjOBJ_JOINT, ("h" + std::to_string(k)).c_str());
      hq_[k] = M->jnt_qposadr[j];
      hv_[k] = M->jnt_dofadr[j];
    }
    // The hand and jaws carry their own weight (the arm holds them): without this, gravity would
    // pull them down within each step and the prescribed hand motion would put them back unseen by
    // the contacts, which then creep (a few mm/s) as if the jaws slid down the object.
    for (int b : {mj_name2id(M, mjOBJ_BODY, "hand"), jaw_body_[0], jaw_body_[1]})
      D->xfrc_applied[6 * b + 2] = M->body_mass[b] * 9.81;
  }

  const Eigen::Vector3d& hand0() const { return hand0_; }
  size_t bodies() const { return object_body_.size(); }
  Eigen::Vector3d object_pos(size_t b) const {
    const int i = object_body_[b];
    return Eigen::Vector3d(D->xpos[3 * i], D->xpos[3 * i + 1], D->xpos[3 * i + 2]) / kM;
  }
  Pose world_from_object(size_t b) const {
    const int i = object_body_[b];
    const Eigen::Quaterniond q(D->xquat[4 * i], D->xquat[4 * i + 1], D->xquat[4 * i + 2], D->xquat[4 * i + 3]);
    return make_pose(q.normalized().toRotationMatrix(), object_pos(b));
  }
  // The object's place relative to the hand, mm.
  Eigen::Vector3d in_hand(size_t b) const { return Eigen::Vector3d(object_pos(b) - (hand0_ + hand_offset_) / kM); }
  double width_mm() const { return open_ - (D->qpos[j0_] + D->qpos[j1_]) / kM; }
  // Whether a jaw touches object b.
  bool touching(size_t b) const {
    const int o = object_body_[b];
    for (int c = 0; c < D->ncon; ++c) {
      const int b1 = M->geom_bodyid[D->contact[c].geom1], b2 = M->geom_bodyid[D->contact[c].geom2];
      const bool jaw1 = b1 == jaw_body_[0] || b1 == jaw_body_[1], jaw2 = b2 == jaw_body_[0] || b2 == jaw_body_[1];
      if ((jaw1 && b2 == o) || (jaw2 && b1 == o)) return true;
    }
    return false;
  }
  bool touching_any() const {
    for (size_t b = 0; b < bodies(); ++b)
      if (touching(b)) return true;
    return false;
  }
  // One step with the hand at p (m, world), moving at v (m/s).
  void step_with_hand_at(const Eigen::Vector3d& p_m, const Eigen::Vector3d& v = Eigen::Vector3d::Zero()) {
    hand_offset_ = p_m - hand0_;
    for (int k = 0; k < 3; ++k) {
      D->qpos[hq_[k]] = hand_offset_[k];
      D->qvel[hv_[k]] = v[k];
    }
    mj_step(M, D);
    peak_contacts_ = std::max(peak_contacts_, D->ncon);
    peak_rows_ = std::max(peak_rows_, D->nefc);
  }
  // The most contacts and constraint rows any step had, against the buffers' sizes.
  int peak_contacts() const { return peak_contacts_; }
  int peak_rows() const { return peak_rows_; }
  int contact_buffer() const { return M->nconmax; }
  int row_buffer() const { return M->njmax; }
  // Whether a step found a buffer full (contacts or rows dropped: the judgment does not stand).
  bool overflowed() const { return D->warning[mjWARN_CONTACTFULL].number > 0 || D->warning[mjWARN_CNSTRFULL].number > 0; }

  // Closes, force-limited, toward fully closed. The object stays where it stands (a propped pose
  // on its prop) until a jaw first touches it; from then on only contacts hold it. Returns whether
  // a jaw touched it.
  bool close(const PhysicsHoldSettings& s) {
    D->ctrl[0] = D->ctrl[1] = open_ / 2 * kM;
    mj_forward(M, D);
    bool touched = false;
    double still = 0;
    for (double t = 0; t < 1.5; t += s.timestep_s) {
      step_with_hand_at(hand0_);
      if (!touched) {
        if (touching_any()) {
          touched = true;
        } else {
          for (size_t k = 0; k < pinned_.size(); ++k) D->qpos[k] = pinned_[k];
          for (size_t k = 0; k < 6 * bodies(); ++k) D->qvel[k] = 0;
        }
      }
      still = std::abs(D->qvel[j0v_]) < 1e-3 && std::abs(D->qvel[j1v_]) < 1e-3 ? still + s.timestep_s : 0;
      if (touched && still > 0.05 && t > 0.1) break;
    }
    return touched;
  }

  void hold_at(const Eigen::Vector3d& p_m, double seconds, double timestep) {
    for (double u = 0; u < seconds; u += timestep) step_with_hand_at(p_m);
  }

  // Up by lift_mm over lift_s, smoothly (zero speed at both ends).
  void lift(const PhysicsHoldSettings& s) {
    for (double u = 0; u < s.lift_s; u += s.timestep_s) {
      const double f = u / s.lift_s, smooth = f * f * (3 - 2 * f);
      const double rate = 6 * f * (1 - f) / s.lift_s;
      step_with_hand_at(hand0_ + Eigen::Vector3d(0, 0, smooth * s.lift_mm * kM),
                        Eigen::Vector3d(0, 0, rate * s.lift_mm * kM));
    }
  }

  // Sideways about `centre`, shake_mm at shake_hz for shake_s.
  void shake(const Eigen::Vector3d& centre, const PhysicsHoldSettings& s) {
    const double w = 2 * std::numbers::pi * s.shake_hz;
    for (double u = 0; u < s.shake_s; u += s.timestep_s) {
      const double a = s.shake_mm * kM * std::sin(w * u);
      const double v = s.shake_mm * kM * w * std::cos(w * u);
      step_with_hand_at(centre + Eigen::Vector3d(a, a, 0), Eigen::Vector3d(v, v, 0));
    }
  }

 private:
  ModelPtr model_;
  DataPtr data_;
  mjModel* M;
  mjData* D;
  double open_;
  Eigen::Vector3d hand0_, hand_offset_ = Eigen::Vector3d::Zero();
  std::vector<int> object_body_;
  int jaw_body_[2], j0_, j0v_, j1_, j1v_, hq_[3], hv_[3];
  int peak_contacts_ = 0, peak_rows_ = 0;
  std::vector<mjtNum> pinned_;
};

}  // namespace

namespace {

// The judgment with room for `ncon` contacts; `overflowed` says whether a buffer filled.
SceneHold judged_with_room(const std::vector<PhysicsBody>& bodies, const Pose& world_from_tool, const Gripper& g,
                           const PhysicsHoldSettings& s, int ncon, bool& overflowed) {
  HoldScene scene(hold_scene(bodies, world_from_tool, g, s, ncon), bodies.size(), world_from_tool, g.max_opening);
  SceneHold out;
  struct Report {
    const HoldScene& scene;
    bool& overflowed;
    ~Report() {
      overflowed = scene.overflowed();
      spdlog::debug("physics: at most {} contacts ({} room) and {} constraint rows ({} room){}", scene.peak_contacts(),
                    scene.contact_buffer(), scene.peak_rows(), scene.row_buffer(), overflowed ? ": full, again with more" : "");
    }
  } report{scene, overflowed};
  PhysicsHold& h = out.hold;
  auto end_poses = [&] {
    for (size_t b = 0; b < bodies.size(); ++b) out.end_poses.push_back(scene.world_from_object(b));
  };
  h.touched = scene.close(s);
  h.width_mm = scene.width_mm();
  for (size_t b = 0; b < bodies.size(); ++b)
    if (scene.touching(b)) out.touched.push_back(int(b));
  if (!h.touched || h.width_mm < 0.5) {
    h.detail = h.touched ? "the jaws closed fully: the object slipped out" : "the jaws closed on nothing";
    end_poses();
    return out;
  }
  // Settle, then each object's place in the jaws; lift, hold, shake sideways, settle.
  scene.hold_at(scene.hand0(), 0.2, s.timestep_s);
  std::vector<Eigen::Vector3d> start, rel0;
  for (size_t b = 0; b < bodies.size(); ++b) {
    start.push_back(scene.object_pos(b));
    rel0.push_back(scene.in_hand(b));
  }
  // The object the judge follows: the first the jaws touch once settled (else the first they touched).
  size_t subject = out.touched.empty() ? 0 : size_t(out.touched.front());
  for (size_t b = 0; b < bodies.size(); ++b)
    if (scene.touching(b)) {
      subject = b;
      break;
    }
  scene.lift(s);
  const double after_lift = (scene.in_hand(subject) - rel0[subject]).norm();
  const Eigen::Vector3d top = scene.hand0() + Eigen::Vector3d(0, 0, s.lift_mm * kM);
  scene.hold_at(top, s.hold_s, s.timestep_s);
  const double after_hold = (scene.in_hand(subject) - rel0[subject]).norm();
  scene.shake(top, s);
  scene.hold_at(top, 0.2, s.timestep_s);
  // The verdict. Held: an object rose with the jaws and is still between them. It may have turned
  // in them (a cylinder across its diameter swings about the closing line): that is reported, not a drop.
  for (size_t b = 0; b < bodies.size(); ++b) {
    const double rise = scene.object_pos(b).z() - start[b].z(), slip = (scene.in_hand(b) - rel0[b]).norm();
    if (out.held < 0 && rise > 0.8 * s.lift_mm && scene.touching(b) && slip < s.slip_limit_mm) {
      out.held = int(b);
      subject = b;
    }
  }
  h.rise_mm = scene.object_pos(subject).z() - start[subject].z();
  h.slip_mm = (scene.in_hand(subject) - rel0[subject]).norm();
  h.touching_at_end = scene.touching(subject);
  h.width_at_end_mm = scene.width_mm();
  h.held = out.held >= 0;
  char b[240];
  std::snprintf(b, sizeof b,
                "the object rose %.1f mm of %.0f and moved %.1f mm in the jaws (%.1f lifted, %.1f held, then shaken; "
                "closed to %.1f mm)",
                h.rise_mm, s.lift_mm, h.slip_mm, after_lift, after_hold, h.width_mm);
  h.detail = h.held ? std::string("held: ") + b : std::string("dropped: ") + b;
  end_poses();
  return out;
}

}  // namespace

SceneHold judge_scene_hold_with_physics(const std::vector<PhysicsBody>& bodies, const Pose& world_from_tool,
                                        const Gripper& g, const PhysicsHoldSettings& s) {
  int ncon = contact_buffer(bodies);
  for (int round = 0;; ++round, ncon *= 2) {
    bool overflowed = false;
    SceneHold out = judged_with_room(bodies, world_from_tool, g, s, ncon, overflowed);
    if (!overflowed) return out;
    if (round == 3) throw PipelineError("physics: the scene needs more than " + std::to_string(ncon) + " contacts");
  }
}

PhysicsHold judge_hold_with_physics(const SimObject& object, const Pose& world_from_object, const Pose& world_from_tool,
                                    const Gripper& g, const PhysicsHoldSettings& s) {
  return judge_scene_hold_with_physics({PhysicsBody{&object, world_from_object}}, world_from_tool, g, s).hold;
}

namespace {

std::vector<Pose> settled_with_room(const std::vector<PhysicsBody>& bodies, double seconds, const PhysicsHoldSettings& s,
                                    int ncon, bool& overflowed) {
  std::ostringstream x;
  x << scene_header(s, ncon) << "<asset>" << body_assets(bodies) << "</asset>\n<worldbody>\n"
    << "<geom name=\"table\" type=\"plane\" size=\"1 1 0.01\" contype=\"1\" conaffinity=\"1\"/>\n"
    << body_elements(bodies, s.density_kg_m3) << "</worldbody>\n</mujoco>\n";
  const ModelPtr model = load_mjcf(x.str());
  const DataPtr data(mj_makeData(model.get()));
  for (double t = 0; t < seconds; t += s.timestep_s) mj_step(model.get(), data.get());
  overflowed = data->warning[mjWARN_CONTACTFULL].number > 0 || data->warning[mjWARN_CNSTRFULL].number > 0;
  std::vector<Pose> out;
  for (size_t b = 0; b < bodies.size(); ++b) {
    const int i = mj_name2id(model.get(), mjOBJ_BODY, ("object" + std::to_string(b)).c_str());
    const mjtNum* q = data->xquat + 4 * i;
    const Eigen::Quaterniond r(q[0], q[1], q[2], q[3]);
    out.push_back(make_pose(r.normalized().toRotationMatrix(),
                            Eigen::Vector3d(data->xpos[3 * i], data->xpos[3 * i + 1], data->xpos[3 * i + 2]) / kM));
  }
  return out;
}

}  // namespace

std::vector<Pose> settle_with_physics(const std::vector<PhysicsBody>& bodies, double seconds,
                                      const PhysicsHoldSettings& s) {
  for (int ncon = contact_buffer(bodies), round = 0;; ncon *= 2, ++round) {
    bool overflowed = false;
    std::vector<Pose> out = settled_with_room(bodies, seconds, s, ncon, overflowed);
    if (!overflowed) return out;
    if (round == 3) throw PipelineError("physics: the scene needs more than " + std::to_string(ncon) + " contacts");
  }
}

}  // namespace beamgrasp::sim
