#include "ppm/plant_output.h"

#include <cstdint>

#include "io/geojson.h"
#include "io/json_text.h"

namespace gf::ppm {

void append_plant_feature(std::string& out, const Lot& lot, std::size_t n, const Plant& p,
                          const SpeciesCatalogue& catalogue, const geo::Projection& projection, int decimals) {
  using io::append_json_integer;
  using io::append_json_number;
  using io::append_json_string;
  using io::round_to;
  const geo::Vec2 q = projection.reverse(p.position);
  out += "{\"geometry\":{\"coordinates\":[";
  append_json_number(out, round_to(q.x, decimals));
  out += ',';
  append_json_number(out, round_to(q.y, decimals));
  out += "],\"type\":\"Point\"},\"properties\":";
  io::JsonObjectText props(out);
  props.key("age");
  append_json_number(out, round_to(p.age, 1));
  props.key("crown_radius");
  append_json_number(out, round_to(p.crown_radius, 3));
  props.key("height");
  append_json_number(out, round_to(p.height, 3));
  props.key("id");
  // "LOT/n": the lot id's string with "/n" before its closing quote (neither
  // needs escaping).
  append_json_string(out, lot.id);
  out.pop_back();
  out += '/';
  append_json_integer(out, static_cast<std::int64_t>(n));
  out += '"';
  props.key("kind");
  append_json_string(out, p.tree ? "tree" : "shrub");
  props.key("layer");
  append_json_integer(out, p.layer);
  props.key("lot_id");
  append_json_string(out, lot.id);
  props.key("pruning");
  append_json_number(out, round_to(p.pruning, 3));
  props.key("radius");
  append_json_number(out, round_to(p.radius, 3));
  props.key("species");
  append_json_string(out, catalogue.species[static_cast<std::size_t>(p.species)].id);
  props.key("strategy");
  append_json_string(out, strategy_name(p.strategy));
  props.close();
  out += ",\"type\":\"Feature\"}";
}

}  // namespace gf::ppm
