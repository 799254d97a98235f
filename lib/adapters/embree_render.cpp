// The only file that includes Embree: ray-traced previews (io/render.h).
#include <algorithm>
#include <cmath>
#include <limits>

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "io/render.h"

namespace gf::io {

namespace {

struct V3 {
  double x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(V3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 unit(V3 a) {
  const double l = std::sqrt(dot(a, a));
  return l > 0 ? a * (1.0 / l) : V3{0, 0, 1};
}
V3 direction(double azimuth_deg, double elevation_deg) {
  const double a = azimuth_deg * M_PI / 180.0, e = elevation_deg * M_PI / 180.0;
  return {std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), std::sin(e)};  // x east, y north
}

// Owns the Embree device and scene.
struct EmbreeScene {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  EmbreeScene() {
    device = rtcNewDevice("threads=1");  // rays are traced from TBB tasks; Embree builds alone
    if (!device) throw WriteError("preview", "Embree device could not be created");
    scene = rtcNewScene(device);
  }
  ~EmbreeScene() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;
};

}  // namespace

std::string render_png(const std::vector<RenderMesh>& meshes, const RenderOptions& o) {
  return encode_rgb_png(render_rgb(meshes, o), o.width, o.height);
}

std::vector<std::uint8_t> render_rgb(const std::vector<RenderMesh>& meshes, const RenderOptions& o) {
  // Scene bounds.
  V3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), 0.0};
  V3 hi{-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), 0.0};
  std::size_t triangles = 0;
  for (const RenderMesh& m : meshes) {
    for (std::size_t i = 0; i + 2 < m.positions.size(); i += 3) {
      lo = {std::min(lo.x, double(m.positions[i])), std::min(lo.y, double(m.positions[i + 1])),
            std::min(lo.z, double(m.positions[i + 2]))};
      hi = {std::max(hi.x, double(m.positions[i])), std::max(hi.y, double(m.positions[i + 1])),
            std::max(hi.z, double(m.positions[i + 2]))};
    }
    triangles += m.indices.size() / 3;
  }
  if (triangles == 0) throw InputError("preview", "nothing to render");
  if (o.frame_given) {
    lo = {o.frame_lo[0], o.frame_lo[1], o.frame_lo[2]};
    hi = {o.frame_hi[0], o.frame_hi[1], o.frame_hi[2]};
  }

  EmbreeScene es;
  std::vector<Rgb> colour_of;  // by geometry id
  std::vector<int> layer_of;   // by geometry id
  for (const RenderMesh& m : meshes) {
    if (m.indices.size() < 3) continue;
    if (m.layer < 0 || m.layer > 31)
      throw InputError("preview", "layer " + std::to_string(m.layer) + " is not in 0..31");
    RTCGeometry g = rtcNewGeometry(es.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryMask(g, 1u << m.layer);
    const std::size_t nv = m.positions.size() / 3, nt = m.indices.size() / 3;
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
    auto* t = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
    std::copy(m.positions.begin(), m.positions.begin() + static_cast<std::ptrdiff_t>(3 * nv), v);
    for (std::size_t i = 0; i < 3 * nt; ++i) t[i] = std::min<unsigned>(m.indices[i], static_cast<unsigned>(nv - 1));
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(es.scene, g);
    rtcReleaseGeometry(g);
    if (colour_of.size() <= id) colour_of.resize(id + 1), layer_of.resize(id + 1);
    colour_of[id] = m.colour;
    layer_of[id] = m.layer;
  }
  rtcCommitScene(es.scene);

  // Camera on a circle around the centre, far enough to see the whole box.
  const V3 centre{0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y), 0.35 * (lo.z + hi.z)};
  const double radius = 0.5 * std::sqrt(dot(hi - lo, hi - lo)) + 1.0;
  const float depth_tolerance = static_cast<float>(kLayerDepth * radius);
  const double fov = o.fov_deg * M_PI / 180.0;
  const V3 back = direction(o.azimuth_deg, o.elevation_deg);
  const V3 eye = centre + back * (0.75 * radius / std::sin(0.5 * fov));
  const V3 forward = unit(centre - eye);
  const V3 right = unit(cross(forward, {0, 0, 1}));
  const V3 up = cross(right, forward);
  const double aspect = static_cast<double>(o.width) / o.height;
  const double half_h = std::tan(0.5 * fov), half_w = half_h * aspect;
  const V3 sun = direction(o.sun_azimuth_deg, o.sun_elevation_deg);

  auto shade = [&](V3 origin, V3 dir) -> V3 {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh{};
    rh.ray.org_x = static_cast<float>(origin.x);
    rh.ray.org_y = static_cast<float>(origin.y);
    rh.ray.org_z = static_cast<float>(origin.z);
    rh.ray.dir_x = static_cast<float>(dir.x);
    rh.ray.dir_y = static_cast<float>(dir.y);
    rh.ray.dir_z = static_cast<float>(dir.z);
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = 0xFFFFFFFFu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(es.scene, &ctx, &rh);
    // A higher layer within the depth tolerance of the hit wins.
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID && layer_of[rh.hit.geomID] < 31) {
      RTCRayHit up = rh;
      const float t = rh.ray.tfar;
      up.ray.tnear = std::max(0.0f, t - depth_tolerance);
      up.ray.tfar = t + depth_tolerance;
      up.ray.mask = ~((2u << layer_of[rh.hit.geomID]) - 1u);
      up.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      RTCIntersectContext uctx;
      rtcInitIntersectContext(&uctx);
      rtcIntersect1(es.scene, &uctx, &up);
      if (up.hit.geomID != RTC_INVALID_GEOMETRY_ID) rh = up;
    }
    // The ground plane z = 0 where the ray meets it before any mesh.
    const double t_ground = dir.z < 0 ? -origin.z / dir.z : std::numeric_limits<double>::infinity();
    const bool mesh_hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID && rh.ray.tfar < t_ground;
    if (!mesh_hit && !std::isfinite(t_ground)) return {o.sky.r / 255.0, o.sky.g / 255.0, o.sky.b / 255.0};
    const double t = mesh_hit ? rh.ray.tfar : t_ground;
    const V3 p = origin + dir * t;
    V3 n = mesh_hit ? unit({rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z}) : V3{0, 0, 1};
    if (dot(n, dir) > 0) n = n * -1.0;  // two-sided (leaves)
    const Rgb c = mesh_hit ? colour_of[rh.hit.geomID] : o.ground;
    // Shadow ray towards the sun.
    RTCRay sr{};
    const V3 so = p + n * 0.01;
    sr.org_x = static_cast<float>(so.x);
    sr.org_y = static_cast<float>(so.y);
    sr.org_z = static_cast<float>(so.z);
    sr.dir_x = static_cast<float>(sun.x);
    sr.dir_y = static_cast<float>(sun.y);
    sr.dir_z = static_cast<float>(sun.z);
    sr.tnear = 0.0f;
    sr.tfar = std::numeric_limits<float>::infinity();
    sr.mask = 0xFFFFFFFFu;
    RTCIntersectContext sctx;
    rtcInitIntersectContext(&sctx);
    rtcOccluded1(es.scene, &sctx, &sr);
    const bool lit = sr.tfar >= 0.0f;  // Embree sets tfar = -inf when occluded
    const double light = 0.35 + 0.2 * (0.5 + 0.5 * n.z) + (lit ? 0.55 * std::max(0.0, dot(n, sun)) : 0.0);
    return {c.r / 255.0 * light, c.g / 255.0 * light, c.b / 255.0 * light};
  };

  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(o.width) * o.height * 3);
  tbb::parallel_for(0, o.height, [&](int y) {
    for (int x = 0; x < o.width; ++x) {
      V3 sum{0, 0, 0};
      for (int sy = 0; sy < 2; ++sy)
        for (int sx = 0; sx < 2; ++sx) {
          const double u = ((x + 0.25 + 0.5 * sx) / o.width * 2.0 - 1.0) * half_w;
          const double v = (1.0 - (y + 0.25 + 0.5 * sy) / o.height * 2.0) * half_h;
          sum = sum + shade(eye, unit(forward + right * u + up * v));
        }
      std::uint8_t* px = &rgb[(static_cast<std::size_t>(y) * o.width + x) * 3];
      px[0] = static_cast<std::uint8_t>(std::lround(std::clamp(sum.x * 0.25, 0.0, 1.0) * 255.0));
      px[1] = static_cast<std::uint8_t>(std::lround(std::clamp(sum.y * 0.25, 0.0, 1.0) * 255.0));
      px[2] = static_cast<std::uint8_t>(std::lround(std::clamp(sum.z * 0.25, 0.0, 1.0) * 255.0));
    }
  });
  return rgb;
}

}  // namespace gf::io
