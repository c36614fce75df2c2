#include "engine/core/raycast.hpp"

#include <embree3/rtcore.h>

#include <cmath>
#include <numeric>
#include <stdexcept>

namespace beamgrasp {

namespace {

RTCDevice shared_device() {
  // One device for the process; Embree devices are thread-safe and costly to create. No thread
  // count in the configuration: Embree's TBB tasking keeps a static tbb::global_control at the
  // count it is given (RenderKit/embree#507), and "threads=1" held every parallel loop of the
  // whole process (the pipeline's, the planner's, the evaluation's) to one thread.
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (!d) throw std::runtime_error("Embree: rtcNewDevice failed");
    return d;
  }();
  return device;
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

std::vector<TriangleMesh> connected_components(const TriangleMesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& t : mesh.triangles)
    for (int k = 1; k < 3; ++k) {
      const int a = find_root(parent, t[0]), b = find_root(parent, t[k]);
      if (a != b) parent[b] = a;
    }
  // Components in the order their first triangle comes, vertices in the order they are first
  // used. A vertex belongs to one component only, so one index table serves them all.
  std::vector<int> component_of_root(mesh.vertices.size(), -1), local(mesh.vertices.size(), -1);
  std::vector<TriangleMesh> out;
  for (const auto& t : mesh.triangles) {
    int& component = component_of_root[size_t(find_root(parent, t[0]))];
    if (component < 0) {
      component = static_cast<int>(out.size());
      out.emplace_back();
    }
    TriangleMesh& c = out[size_t(component)];
    Eigen::Vector3i nt;
    for (int k = 0; k < 3; ++k) {
      int& vi = local[size_t(t[k])];
      if (vi < 0) {
        vi = static_cast<int>(c.vertices.size());
        c.vertices.push_back(mesh.vertices[t[k]]);
      }
      nt[k] = vi;
    }
    c.triangles.push_back(nt);
  }
  return out;
}

struct RayScene::Impl {
  RTCScene scene = nullptr;
  std::vector<int> tags;  // per geometry id
  bool committed = false;
};

RayScene::RayScene(BuildQuality quality) : impl_(std::make_unique<Impl>()) {
  impl_->scene = rtcNewScene(shared_device());
  rtcSetSceneBuildQuality(impl_->scene, quality == BuildQuality::High ? RTC_BUILD_QUALITY_HIGH : RTC_BUILD_QUALITY_MEDIUM);
}

RayScene::~RayScene() {
  if (impl_ && impl_->scene) rtcReleaseScene(impl_->scene);
}
RayScene::RayScene(RayScene&&) noexcept = default;
RayScene& RayScene::operator=(RayScene&&) noexcept = default;

int RayScene::add_mesh(const TriangleMesh& mesh, int tag) {
  const auto parts = connected_components(mesh);
  for (const auto& part : parts) {
    RTCGeometry g = rtcNewGeometry(shared_device(), RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), part.vertices.size()));
    for (size_t i = 0; i < part.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(part.vertices[i][k]);
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), part.triangles.size()));
    for (size_t i = 0; i < part.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) ib[3 * i + k] = static_cast<unsigned>(part.triangles[i][k]);
    const unsigned id = rtcAttachGeometry(impl_->scene, g);
    // One mask bit per component (modulo 32) lets `inside` count each component's crossings alone.
    rtcSetGeometryMask(g, 1u << (id % 32));
    rtcCommitGeometry(g);
    rtcReleaseGeometry(g);
    if (impl_->tags.size() <= id) impl_->tags.resize(id + 1, 0);
    impl_->tags[id] = tag;
  }
  impl_->committed = false;
  return static_cast<int>(parts.size());
}

void RayScene::commit() {
  rtcCommitScene(impl_->scene);
  impl_->committed = true;
}

namespace {
RTCRayHit make_ray(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tnear, double tfar,
                   unsigned mask = 0xFFFFFFFFu) {
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(o.x());
  rh.ray.org_y = static_cast<float>(o.y());
  rh.ray.org_z = static_cast<float>(o.z());
  rh.ray.dir_x = static_cast<float>(d.x());
  rh.ray.dir_y = static_cast<float>(d.y());
  rh.ray.dir_z = static_cast<float>(d.z());
  rh.ray.tnear = static_cast<float>(tnear);
  rh.ray.tfar = static_cast<float>(tfar);
  rh.ray.mask = mask;  // Debian's Embree has ray masks enabled: all bits unless told
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}
}  // namespace

RayHit RayScene::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double tnear,
                           double tfar) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = make_ray(origin, dir, tnear, tfar);
  rtcIntersect1(impl_->scene, &ctx, &rh);
  RayHit out;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
  out.hit = true;
  out.t = rh.ray.tfar;
  // Embree's Ng is the right-hand-rule normal (v1 - v0) x (v2 - v0), unnormalised: outward for
  // a counter-clockwise mesh.
  out.normal = Eigen::Vector3d(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
  out.geometry = rh.hit.geomID;
  out.tag = impl_->tags[rh.hit.geomID];
  return out;
}

bool RayScene::occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double tnear,
                        double tfar) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray = make_ray(origin, dir, tnear, tfar).ray;
  rtcOccluded1(impl_->scene, &ctx, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar = -inf on a hit
}

bool RayScene::inside(const Eigen::Vector3d& p, int tag) const {
  // A direction unlikely to graze edges or lie in any axis-aligned face. Each component is counted
  // alone (through its mask bit), so coincident faces of two touching components cannot hide one
  // another's crossing.
  const Eigen::Vector3d dir = Eigen::Vector3d(0.3129, 0.2417, 0.9185).normalized();
  RTCIntersectContext ctx;
  for (unsigned g = 0; g < impl_->tags.size(); ++g) {
    if (tag >= 0 && impl_->tags[g] != tag) continue;
    int crossings = 0;
    float t = 0.0f;
    for (int guard = 0; guard < 100000; ++guard) {
      rtcInitIntersectContext(&ctx);
      RTCRayHit rh = make_ray(p, dir, t, 1e30, 1u << (g % 32));
      rtcIntersect1(impl_->scene, &ctx, &rh);
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
      if (rh.hit.geomID == g) ++crossings;
      t = std::nextafter(rh.ray.tfar, 1e30f) + 1e-5f;
    }
    if (crossings % 2) return true;
  }
  return false;
}

}  // namespace beamgrasp
