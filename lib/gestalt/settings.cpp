// --config and --camera for gestalt-group (gestalt/settings.h).
#include "gestalt/settings.h"

#include <cmath>
#include <functional>
#include <map>

#include "core/error.h"

namespace gf::gestalt {

namespace {

using Json = nlohmann::json;

// A number at `key` within [lo, hi].
double number(const Json& v, const std::string& where, const std::string& key, double lo, double hi) {
  if (!v.is_number()) throw InputError(where, key + " must be a number");
  const double x = v.get<double>();
  if (!(x >= lo && x <= hi))
    throw InputError(where, key + " = " + v.dump() + " is outside [" + Json(lo).dump() + ", " + Json(hi).dump() + "]");
  return x;
}

int integer(const Json& v, const std::string& where, const std::string& key, int lo, int hi) {
  const double x = number(v, where, key, lo, hi);
  if (x != std::floor(x)) throw InputError(where, key + " must be a whole number");
  return static_cast<int>(x);
}

// Calls the setter of each key of the object at `section`; unknown keys throw.
void section(const Json& doc, const std::string& where, const std::string& name,
             const std::map<std::string, std::function<void(const Json&, const std::string&)>>& setters) {
  if (!doc.contains(name)) return;
  const Json& obj = doc.at(name);
  if (!obj.is_object()) throw InputError(where, name + " must be an object");
  for (const auto& [key, value] : obj.items()) {
    const auto it = setters.find(key);
    if (it == setters.end()) {
      std::string known;
      for (const auto& [k, f] : setters) known += (known.empty() ? "" : ", ") + k;
      throw InputError(where, "unknown setting " + name + "." + key + " (known: " + known + ")");
    }
    it->second(value, name + "." + key);
  }
}

Vec3 vector3(const Json& v, const std::string& where, const std::string& key) {
  if (!v.is_array() || v.size() != 3) throw InputError(where, key + " must be an array of three numbers");
  Vec3 out{};
  for (std::size_t k = 0; k < 3; ++k) out[k] = number(v[k], where, key, -1e12, 1e12);
  return out;
}

}  // namespace

void apply_grouping_config(const Json& doc, const std::string& where, GroupingSettings& s) {
  if (!doc.is_object()) throw InputError(where, "the configuration must be a JSON object");
  for (const auto& [key, value] : doc.items())
    if (key != "proximity" && key != "candidates" && key != "similarity" && key != "energy" && key != "visibility")
      throw InputError(where,
                       "unknown section " + key + " (known: proximity, candidates, similarity, energy, visibility)");
  auto num = [&](double& target, double lo, double hi) {
    return [&target, lo, hi, &where](const Json& v, const std::string& k) { target = number(v, where, k, lo, hi); };
  };
  auto whole = [&](int& target, int lo, int hi) {
    return [&target, lo, hi, &where](const Json& v, const std::string& k) { target = integer(v, where, k, lo, hi); };
  };
  ProximityOptions& p = s.proximity;
  section(doc, where, "proximity", {{"k", whole(p.k, 1, 64)}, {"samples", whole(p.samples, 0, 65536)}});
  CandidateOptions& c = s.candidates;
  section(doc, where, "candidates",
          {{"t_p", num(c.t_p, 0, 1e9)},
           {"t_p_relative", num(c.t_p_relative, 0, 1)},
           {"t_p_element", num(c.t_p_element, 0, 1e6)},
           {"t_s", num(c.t_s, 0, 1)},
           {"t_l", num(c.t_l, 0, 1)},
           {"t_angle", num(c.t_angle, 0, M_PI)},
           {"min_size", whole(c.min_size, 2, 1 << 30)},
           {"similarity_k", whole(c.similarity_k, 0, 64)},
           {"like_k", whole(c.like_k, 0, 64)},
           {"t_facing", num(c.t_facing, 0, M_PI)},
           {"t_plane", num(c.t_plane, 0, M_PI)},
           {"facing_min", num(c.facing_min, 0, 1)},
           {"max_gap", whole(c.max_gap, 0, 64)},
           {"region_host", num(c.region_host, 0, 1)},
           {"region_depth", num(c.region_depth, 0, 10)},
           {"region_size_octaves", num(c.region_size_octaves, 0, 4)},
           {"region_size_step", num(c.region_size_step, 0, 4)},
           {"region_angle", num(c.region_angle, 0, M_PI / 2)}});
  mesh::SimilarityWeights& w = c.weights;
  section(doc, where, "similarity",
          {{"d2", num(w.d2, 0, 1e6)}, {"ratios", num(w.ratios, 0, 1e6)}, {"size", num(w.size, 0, 1e6)}});
  if (!(w.d2 + w.ratios + w.size > 0)) throw InputError(where, "similarity weights must not all be 0");
  EnergyOptions& e = s.energy;
  e.weights = w;
  section(doc, where, "energy",
          {{"singleton_cost", num(e.singleton_cost, 0, 1e6)},
           {"visibility_floor", num(e.visibility_floor, 0, 1)},
           {"proximity_dissimilarity", num(e.proximity_dissimilarity, 0, 1e6)},
           {"type_cost",
            [&](const Json& v, const std::string& k) {
              if (!v.is_array() || v.size() != 3)
                throw InputError(where, k + " must be three numbers: proximity, similarity, regularity");
              for (std::size_t t = 0; t < 3; ++t) e.type_cost[t] = number(v[t], where, k, 0, 1e6);
            }},
           {"smoothness", num(e.smoothness, 0, 1e6)},
           {"group_cost", num(e.group_cost, 0, 1e6)},
           {"singleton_label_cost", num(e.singleton_label_cost, 0, 1e6)},
           {"repetition_allowance", num(e.repetition_allowance, 0, 1)}});
  VisibilityOptions& v = s.visibility;
  section(doc, where, "visibility",
          {{"views", whole(v.views, 1, 4096)},
           {"resolution", whole(v.resolution, 8, 4096)},
           {"rays_per_element", whole(v.rays_per_element, 1, 65536)},
           {"layer_depth", num(v.layer_depth, 0, 1e6)},
           {"eye_height", num(v.eye_height, 0, 1e6)}});
}

void apply_camera(const Json& doc, const std::string& where, VisibilityOptions& v) {
  if (!doc.is_object()) throw InputError(where, "the camera must be a JSON object");
  for (const auto& [key, value] : doc.items())
    if (key != "position" && key != "target" && key != "direction")
      throw InputError(where, "unknown camera key " + key + " (known: position, target, direction)");
  Vec3 d{};
  if (doc.contains("direction")) {
    if (doc.contains("position") || doc.contains("target"))
      throw InputError(where, "give either direction or position and target");
    d = vector3(doc.at("direction"), where, "direction");
  } else if (doc.contains("position") && doc.contains("target")) {
    const Vec3 a = vector3(doc.at("position"), where, "position"), b = vector3(doc.at("target"), where, "target");
    d = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  } else {
    throw InputError(where, "give direction, or position and target");
  }
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(len > 0) || !std::isfinite(len)) throw InputError(where, "the camera direction has no length");
  v.has_camera = true;
  for (int k = 0; k < 3; ++k) v.camera_direction[k] = d[k] / len;
}

}  // namespace gf::gestalt
