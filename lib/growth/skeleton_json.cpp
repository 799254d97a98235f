#include "growth/skeleton_json.h"

#include <cmath>

namespace gf::growth {

namespace {

double round_to(double v, double scale) {
  const double r = std::round(v * scale) / scale;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

nlohmann::json point(Vec3 p) {
  return nlohmann::json::array({round_to(p.x, 1e3), round_to(p.y, 1e3), round_to(p.z, 1e3)});
}

}  // namespace

nlohmann::json skeleton_to_json(const Skeleton& s) {
  nlohmann::json nodes = nlohmann::json::array(), parents = nlohmann::json::array(), radii = nlohmann::json::array(),
                 leaves = nlohmann::json::array();
  for (std::size_t i = 0; i < s.size(); ++i) {
    nodes.push_back(point(s.position[i]));
    parents.push_back(i < s.parent.size() ? s.parent[i] : -1);
    radii.push_back(i < s.radius.size() ? round_to(s.radius[i], 1e4) : 0.0);
    leaves.push_back(i < s.leaf.size() ? int(s.leaf[i]) : 0);
  }
  return {{"id", s.plant_id},           {"species", s.species},          {"base", point(s.base)},
          {"nodes", std::move(nodes)},  {"parents", std::move(parents)}, {"radii", std::move(radii)},
          {"leaves", std::move(leaves)}};
}

std::string skeletons_to_json(const std::vector<const Skeleton*>& skeletons, const nlohmann::json& frame) {
  nlohmann::json plants = nlohmann::json::array();
  for (const Skeleton* s : skeletons) plants.push_back(skeleton_to_json(*s));
  const nlohmann::json doc = {{"frame", frame}, {"plants", std::move(plants)}};
  return doc.dump() + "\n";
}

}  // namespace gf::growth
