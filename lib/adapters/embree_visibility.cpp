// Embree ray casting for the visibility terms (gestalt/visibility.h): one
// triangle geometry per element, geometry id = element id. Which hits count
// is decided in a context filter callback (Embree 3's
// RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION), so a ray passes through the
// ignored elements exactly instead of being restarted past each hit.
#include <algorithm>
#include <cmath>
#include <limits>

#include <embree3/rtcore.h>

#include "core/error.h"
#include "gestalt/visibility.h"

namespace gf::gestalt::detail {

namespace {

// The context is the first member, so the filter can cast back to these.
struct BlockContext {
  RTCIntersectContext base;
  std::uint32_t self;
  std::int32_t group;
  const std::vector<std::int32_t>* group_of;
  const ElementScene::Layers* layers;  // may be null: every other element blocks
};

struct CollectContext {
  RTCIntersectContext base;
  std::vector<std::uint32_t>* hits;
  std::vector<double>* distances;  // may be null
  float nearest_t;
  std::int64_t nearest;
};

// The distance from the ray's origin to the plane of the triangle it hit.
float plane_distance(const RTCFilterFunctionNArguments* args, unsigned i) {
  const unsigned n = args->N;
  const float nx = RTCHitN_Ng_x(args->hit, n, i), ny = RTCHitN_Ng_y(args->hit, n, i),
              nz = RTCHitN_Ng_z(args->hit, n, i);
  const float len = std::sqrt(nx * nx + ny * ny + nz * nz);
  if (!(len > 0.0f)) return std::numeric_limits<float>::infinity();
  const float along = (RTCRayN_dir_x(args->ray, n, i) * nx + RTCRayN_dir_y(args->ray, n, i) * ny +
                       RTCRayN_dir_z(args->ray, n, i) * nz) /
                      len;
  return RTCRayN_tfar(args->ray, n, i) * std::abs(along);
}

// Hits on p itself or its group do not block: reject them and traversal goes
// on. With layers, neither does a larger part (a lower layer) whose surface
// the ray's origin lies within the layer depth of: p lies on it or just
// behind it.
void block_filter(const RTCFilterFunctionNArguments* args) {
  const auto* c = reinterpret_cast<const BlockContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (!args->valid[i]) continue;
    const unsigned g = RTCHitN_geomID(args->hit, args->N, i);
    if (g == c->self || (c->group >= 0 && (*c->group_of)[g] == c->group)) {
      args->valid[i] = 0;
    } else if (c->layers && c->self < c->layers->layer.size() && g < c->layers->layer.size() &&
               c->layers->layer[g] < c->layers->layer[c->self] &&
               plane_distance(args, i) < static_cast<float>(c->layers->depth)) {
      args->valid[i] = 0;
    }
  }
}

// Records every hit and rejects it, so tfar stays open and the ray meets all.
void collect_filter(const RTCFilterFunctionNArguments* args) {
  auto* c = reinterpret_cast<CollectContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (!args->valid[i]) continue;
    const unsigned g = RTCHitN_geomID(args->hit, args->N, i);
    const float t = RTCRayN_tfar(args->ray, args->N, i);  // the hit distance while filtering
    const auto at = std::find(c->hits->begin(), c->hits->end(), g);
    if (at == c->hits->end()) {
      c->hits->push_back(g);
      if (c->distances) c->distances->push_back(t);
    } else if (c->distances) {
      double& d = (*c->distances)[static_cast<std::size_t>(at - c->hits->begin())];
      d = std::min(d, static_cast<double>(t));
    }
    if (t < c->nearest_t) {
      c->nearest_t = t;
      c->nearest = g;
    }
    args->valid[i] = 0;
  }
}

}  // namespace

struct ElementScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  mesh::Vec3 centre{0, 0, 0};  // subtracted before going to float: large map coordinates keep their precision
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  RTCRay ray(const mesh::Vec3& origin, const mesh::Vec3& direction) const {
    RTCRay r{};
    r.org_x = static_cast<float>(origin[0] - centre[0]);
    r.org_y = static_cast<float>(origin[1] - centre[1]);
    r.org_z = static_cast<float>(origin[2] - centre[2]);
    r.dir_x = static_cast<float>(direction[0]);
    r.dir_y = static_cast<float>(direction[1]);
    r.dir_z = static_cast<float>(direction[2]);
    r.tnear = 0.0f;
    r.tfar = std::numeric_limits<float>::infinity();
    r.mask = 0xFFFFFFFFu;
    return r;
  }
};

ElementScene::ElementScene(const mesh::Model& model) : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice("threads=1");  // rays are traced from TBB tasks; Embree builds alone
  if (!impl_->device) throw WriteError("visibility", "Embree device could not be created");
  if (!rtcGetDeviceProperty(impl_->device, RTC_DEVICE_PROPERTY_FILTER_FUNCTION_SUPPORTED))
    throw WriteError("visibility", "this Embree was built without filter functions");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION | RTC_SCENE_FLAG_ROBUST);

  mesh::Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                std::numeric_limits<double>::max()};
  mesh::Vec3 hi{-lo[0], -lo[1], -lo[2]};
  for (const mesh::Element& e : model.elements)
    for (const mesh::Vec3& p : e.positions)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
  if (lo[0] <= hi[0])
    for (int k = 0; k < 3; ++k) impl_->centre[k] = 0.5 * (lo[k] + hi[k]);

  for (const mesh::Element& e : model.elements) {
    const std::size_t nv = e.positions.size(), nt = e.triangle_count();
    if (nv == 0 || nt == 0) continue;  // nothing to hit
    RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
    auto* t = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
    for (std::size_t i = 0; i < nv; ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(e.positions[i][k] - impl_->centre[k]);
    for (std::size_t i = 0; i < 3 * nt; ++i) t[i] = std::min<unsigned>(e.triangles[i], static_cast<unsigned>(nv - 1));
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(impl_->scene, g, e.id);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE)
    throw InputError("visibility", "Embree could not build the scene (repeated element ids?)");
}

ElementScene::~ElementScene() = default;

bool ElementScene::blocked(const mesh::Vec3& origin, const mesh::Vec3& direction, std::uint32_t self,
                           const std::vector<std::int32_t>& group_of, const Layers* layers) const {
  BlockContext c{};
  c.layers = layers;
  rtcInitIntersectContext(&c.base);
  c.base.filter = block_filter;
  c.self = self;
  c.group = self < group_of.size() ? group_of[self] : -1;
  c.group_of = &group_of;
  RTCRay r = impl_->ray(origin, direction);
  rtcOccluded1(impl_->scene, &c.base, &r);
  return r.tfar < 0.0f;  // Embree sets tfar = -inf when occluded
}

std::int64_t ElementScene::all_hits(const mesh::Vec3& origin, const mesh::Vec3& direction,
                                    std::vector<std::uint32_t>& hits) const {
  return collect(origin, direction, hits, nullptr);
}

std::int64_t ElementScene::all_hits(const mesh::Vec3& origin, const mesh::Vec3& direction,
                                    std::vector<std::uint32_t>& hits, std::vector<double>& distances) const {
  distances.clear();
  return collect(origin, direction, hits, &distances);
}

std::int64_t ElementScene::collect(const mesh::Vec3& origin, const mesh::Vec3& direction,
                                   std::vector<std::uint32_t>& hits, std::vector<double>* distances) const {
  hits.clear();
  CollectContext c{};
  rtcInitIntersectContext(&c.base);
  c.base.filter = collect_filter;
  c.hits = &hits;
  c.distances = distances;
  c.nearest_t = std::numeric_limits<float>::infinity();
  c.nearest = -1;
  RTCRayHit rh{};
  rh.ray = impl_->ray(origin, direction);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &c.base, &rh);
  return c.nearest;
}

}  // namespace gf::gestalt::detail
