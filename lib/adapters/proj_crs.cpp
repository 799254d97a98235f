// The PROJ adapter behind geo/crs.h: one context for the process, network
// access off, every call under one mutex (a PROJ context and its objects
// must not be used from two threads at once).
#include <proj.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <vector>

#include "core/error.h"
#include "geo/crs.h"

namespace gf::geo {

namespace detail {

struct CrsHandle {
  std::string definition;
  PJ* crs = nullptr;
  ~CrsHandle();
};

struct TransformHandle {
  PJ* op = nullptr;
  ~TransformHandle();
};

}  // namespace detail

namespace {

std::mutex& proj_mutex() {
  static std::mutex m;
  return m;
}

void quiet_log(void*, int, const char*) {}

// The process's context; call with proj_mutex() held. Grids are looked up
// where Debian installs them (and in PROJ_DATA when set), not in the user's
// own PROJ folder, so that the same packages give the same results.
PJ_CONTEXT* context() {
  static PJ_CONTEXT* ctx = [] {
    PJ_CONTEXT* c = proj_context_create();
    proj_context_set_enable_network(c, 0);
    proj_log_func(c, nullptr, quiet_log);
    const std::string user = proj_context_get_user_writable_directory(c, 0);
    std::vector<std::string> paths;
    const std::string all = proj_info().searchpath ? proj_info().searchpath : "";
    for (std::size_t start = 0; start <= all.size();) {
      const std::size_t end = std::min(all.find(':', start), all.size());
      const std::string p = all.substr(start, end - start);
      if (!p.empty() && p != user) paths.push_back(p);
      start = end + 1;
    }
    std::vector<const char*> cpaths;
    for (const std::string& p : paths) cpaths.push_back(p.c_str());
    if (!cpaths.empty()) proj_context_set_search_paths(c, static_cast<int>(cpaths.size()), cpaths.data());
    return c;
  }();
  return ctx;
}

const char* name_of(const PJ* obj) {
  const char* n = obj ? proj_get_name(obj) : nullptr;
  return n ? n : "unnamed CRS";
}

// Owns a PJ.
struct PjDeleter {
  void operator()(PJ* p) const { proj_destroy(p); }
};
using PjPtr = std::unique_ptr<PJ, PjDeleter>;

std::string last_error() {
  const int e = proj_context_errno(context());
  const char* s = e ? proj_context_errno_string(context(), e) : nullptr;
  return s ? s : "not understood";
}

// A short form of a long definition for messages.
std::string shorten(const std::string& s) {
  std::string one;
  for (char c : s) one += (c == '\n' || c == '\r' || c == '\t') ? ' ' : c;
  return one.size() > 60 ? one.substr(0, 57) + "..." : one;
}

// The CRS itself for a BoundCRS (a CRS with its transformation to WGS 84 attached).
PjPtr base_crs(const PJ* crs) {
  if (proj_get_type(crs) == PJ_TYPE_BOUND_CRS) return PjPtr(proj_get_source_crs(context(), crs));
  return PjPtr(proj_clone(context(), crs));
}

}  // namespace

detail::CrsHandle::~CrsHandle() {
  std::lock_guard lock(proj_mutex());
  proj_destroy(crs);
}

detail::TransformHandle::~TransformHandle() {
  std::lock_guard lock(proj_mutex());
  proj_destroy(op);
}

Crs Crs::wgs84_lonlat() {
  // EPSG:4326 rather than OGC:CRS84 (the same CRS, latitude first): PROJ
  // then looks for datum shifts among the EPSG registry's operations, as it
  // does for GDAL (ogr2ogr) and QGIS, so that a file converted by them comes
  // back to the same lon/lat here. Axis order is normalised in CrsTransform.
  static const Crs crs = parse("EPSG:4326", "WGS 84");
  return crs;
}

Crs Crs::parse(const std::string& definition, const std::string& where) {
  std::lock_guard lock(proj_mutex());
  // A PROJ string names a CRS only with +type=crs, which users leave out.
  std::string text = definition;
  if (text.rfind("+proj=", 0) == 0 && text.find("+type=crs") == std::string::npos) text += " +type=crs";
  PjPtr obj(text.empty() ? nullptr : proj_create(context(), text.c_str()));
  if (!obj) throw InputError(where, "CRS '" + shorten(definition) + "' is not one PROJ knows (" + last_error() + ")");
  if (!proj_is_crs(obj.get()))
    throw InputError(where, "'" + shorten(definition) + "' is not a coordinate reference system");
  const PJ_TYPE type = proj_get_type(base_crs(obj.get()).get());
  if (type != PJ_TYPE_GEOGRAPHIC_2D_CRS && type != PJ_TYPE_GEOGRAPHIC_3D_CRS && type != PJ_TYPE_GEOGRAPHIC_CRS &&
      type != PJ_TYPE_PROJECTED_CRS && type != PJ_TYPE_COMPOUND_CRS)
    throw InputError(where, "CRS '" + shorten(definition) + "' is not a horizontal (geographic or projected) CRS");
  auto handle = std::make_shared<detail::CrsHandle>();
  handle->definition = definition;
  handle->crs = obj.release();
  Crs crs;
  crs.handle_ = std::move(handle);
  return crs;
}

const std::string& Crs::definition() const { return handle_->definition; }

std::string Crs::name() const {
  std::lock_guard lock(proj_mutex());
  return name_of(handle_->crs);
}

std::optional<std::string> Crs::identifier() const {
  std::lock_guard lock(proj_mutex());
  const PjPtr owned = base_crs(handle_->crs);
  PJ* crs = owned.get();
  std::optional<std::string> id;
  const char* auth = proj_get_id_auth_name(crs, 0);
  const char* code = proj_get_id_code(crs, 0);
  if (auth && code) {
    id = std::string(auth) + ":" + code;
  } else {
    int* confidence = nullptr;
    PJ_OBJ_LIST* list = proj_identify(context(), crs, "EPSG", nullptr, &confidence);
    if (list && proj_list_get_count(list) > 0 && confidence[0] == 100) {
      PJ* match = proj_list_get(context(), list, 0);
      const char* a = proj_get_id_auth_name(match, 0);
      const char* c = proj_get_id_code(match, 0);
      if (a && c) id = std::string(a) + ":" + c;
      proj_destroy(match);
    }
    proj_int_list_destroy(confidence);
    proj_list_destroy(list);
  }
  return id;
}

bool Crs::geographic() const {
  std::lock_guard lock(proj_mutex());
  const PJ_TYPE t = proj_get_type(base_crs(handle_->crs).get());
  return t == PJ_TYPE_GEOGRAPHIC_2D_CRS || t == PJ_TYPE_GEOGRAPHIC_3D_CRS || t == PJ_TYPE_GEOGRAPHIC_CRS;
}

bool Crs::is_wgs84_lonlat() const {
  const Crs& wgs84 = wgs84_lonlat();
  std::lock_guard lock(proj_mutex());
  return proj_is_equivalent_to_with_ctx(context(), base_crs(handle_->crs).get(), wgs84.handle_->crs,
                                        PJ_COMP_EQUIVALENT_EXCEPT_AXIS_ORDER_GEOGCRS);
}

double Crs::metres_per_unit() const {
  std::lock_guard lock(proj_mutex());
  const PjPtr crs = base_crs(handle_->crs);
  double factor = 0.0;
  if (proj_get_type(crs.get()) == PJ_TYPE_PROJECTED_CRS) {
    const PjPtr cs(proj_crs_get_coordinate_system(context(), crs.get()));
    double conv = 0.0;
    if (cs &&
        proj_cs_get_axis_info(context(), cs.get(), 0, nullptr, nullptr, nullptr, &conv, nullptr, nullptr, nullptr))
      factor = conv;
  }
  return factor;
}

std::optional<Box> Crs::area_of_use() const {
  std::lock_guard lock(proj_mutex());
  double w = 0, s = 0, e = 0, n = 0;
  const bool known = proj_get_area_of_use(context(), base_crs(handle_->crs).get(), &w, &s, &e, &n, nullptr);
  // -1000 marks an unknown bound; west > east an area across the antimeridian.
  if (!known || w <= -1000 || s <= -1000 || e <= -1000 || n <= -1000 || w > e) return std::nullopt;
  Box box;
  box.extend(Vec2{w, s});
  box.extend(Vec2{e, n});
  return box;
}

bool Crs::equivalent(const Crs& other) const {
  std::lock_guard lock(proj_mutex());
  // A BoundCRS (WKT 1 with TOWGS84) is the same CRS as its base: the attached
  // shift is one way of reaching WGS 84, not another set of coordinates.
  return proj_is_equivalent_to_with_ctx(context(), base_crs(handle_->crs).get(), base_crs(other.handle_->crs).get(),
                                        PJ_COMP_EQUIVALENT);
}

std::string Crs::wkt(bool esri) const {
  std::lock_guard lock(proj_mutex());
  const PjPtr crs = esri ? base_crs(handle_->crs) : PjPtr(proj_clone(context(), handle_->crs));
  const char* options[] = {"MULTILINE=NO", nullptr};
  const char* text = proj_as_wkt(context(), crs.get(), esri ? PJ_WKT1_ESRI : PJ_WKT2_2019, options);
  const std::string out = text ? text : "";
  if (out.empty()) throw InputError(definition(), "this CRS has no WKT form");
  return out;
}

CrsTransform::CrsTransform(const Crs& from, const Crs& to) : from_(from), to_(to) {
  std::lock_guard lock(proj_mutex());
  const PjPtr op(proj_create_crs_to_crs_from_pj(context(), from.handle().crs, to.handle().crs, nullptr, nullptr));
  PjPtr normalised(op ? proj_normalize_for_visualization(context(), op.get()) : nullptr);
  if (!normalised)
    throw InputError("projection", std::string("no transformation from ") + name_of(from.handle().crs) + " to " +
                                       name_of(to.handle().crs) + " (" + last_error() + ")");
  auto handle = std::make_shared<detail::TransformHandle>();
  handle->op = normalised.release();
  handle_ = std::move(handle);
}

namespace {

Vec2 transform(PJ* op, PJ_DIRECTION direction, Vec2 p, const Crs& from) {
  std::lock_guard lock(proj_mutex());
  proj_errno_reset(op);
  PJ_COORD c = proj_coord(p.x, p.y, 0.0, 0.0);
  const PJ_COORD r = proj_trans(op, direction, c);
  const int err = proj_errno(op);
  if (err || !std::isfinite(r.xy.x) || !std::isfinite(r.xy.y) || r.xy.x == HUGE_VAL) {
    char where[96];
    std::snprintf(where, sizeof where, "(%.10g, %.10g)", p.x, p.y);
    const char* why = err ? proj_context_errno_string(context(), err) : "no finite result";
    proj_errno_reset(op);
    throw InputError("projection", std::string("point ") + where + " in " + name_of(from.handle().crs) +
                                       " cannot be transformed: " + (why ? why : "unknown error"));
  }
  return {r.xy.x, r.xy.y};
}

}  // namespace

Vec2 CrsTransform::forward(Vec2 p) const { return transform(handle_->op, PJ_FWD, p, from_); }
Vec2 CrsTransform::inverse(Vec2 p) const { return transform(handle_->op, PJ_INV, p, to_); }

}  // namespace gf::geo
