#include "ppm/preview.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "io/canvas.h"

namespace gf::ppm {

namespace {

io::Rgb zone_tint(const std::string& zone) {
  if (zone == "residential") return {250, 240, 215};
  if (zone == "commercial") return {245, 225, 230};
  if (zone == "industrial") return {230, 230, 240};
  if (zone == "street") return {235, 235, 235};
  return {232, 244, 222};
}

// A round scale-bar length near a fifth of the width.
double nice_length(double metres) {
  const double p = std::pow(10.0, std::floor(std::log10(metres)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= metres) return m * p;
  return p;
}

}  // namespace

std::string render_preview(const Site& site, const std::vector<LotPlan>& plans,
                           const std::vector<std::vector<Plant>>& plants, const SpeciesCatalogue& catalogue,
                           const PreviewOptions& options) {
  geo::Box world;
  for (const Lot& lot : site.lots) world.extend(lot.box);
  if (world.empty()) world = geo::Box{{0, 0}, {1, 1}};
  world = world.inflated(std::max(world.width(), world.height()) * 0.01 + 1.0);

  std::map<int, std::size_t> species_count;
  std::size_t total = 0;
  for (const auto& lot_plants : plants)
    for (const Plant& p : lot_plants) {
      ++species_count[p.species];
      ++total;
    }
  // The legend shows at most kLegendEntries species (a catalogue of
  // thousands must not grow the image), the rest as a count.
  constexpr std::size_t kLegendEntries = 24;
  const std::size_t shown = std::min(species_count.size(), kLegendEntries);
  const int legend_rows = static_cast<int>(shown + (species_count.size() > shown ? 1 : 0) + 2) / 3;
  const int footer = 56 + 26 * legend_rows;
  io::Canvas canvas(world, options.max_side, 24, footer, {255, 255, 255});

  for (const Lot& lot : site.lots)
    for (const geo::Polygon& part : lot.shape) canvas.fill_polygon(part, zone_tint(lot.zone));
  for (const Road& road : site.roads) canvas.stroke_polyline(road.line, {205, 205, 205}, 3.0);

  // Envelope: the clearance band around walls, discs at doors and windows.
  double max_walls = 0.0;
  for (const LotPlan& plan : plans) max_walls = std::max(max_walls, plan.envelope.walls);
  const Envelope env = plans.empty() ? Envelope{} : plans.front().envelope;
  const io::Rgb envelope_colour{190, 215, 240};
  for (const Building& b : site.buildings) {
    if (!b.box.overlaps(world)) continue;
    for (const geo::Polygon& part : b.footprint) {
      canvas.stroke_ring_metres(part.outer, envelope_colour, 2.0 * max_walls);
      for (const geo::Ring& h : part.holes) canvas.stroke_ring_metres(h, envelope_colour, 2.0 * max_walls);
    }
    for (geo::Vec2 d : b.doors) canvas.fill_circle(d, env.doors, envelope_colour);
    for (geo::Vec2 w : b.windows) canvas.fill_circle(w, env.windows, envelope_colour);
  }
  for (const Building& b : site.buildings) {
    if (!b.box.overlaps(world)) continue;
    for (const geo::Polygon& part : b.footprint) canvas.fill_polygon(part, {150, 150, 150});
  }
  for (const Lot& lot : site.lots)
    for (const geo::Polygon& part : lot.shape) {
      canvas.stroke_ring(part.outer, {120, 110, 90}, 1.0);
      for (const geo::Ring& h : part.holes) canvas.stroke_ring(h, {120, 110, 90}, 1.0);
    }

  canvas.begin_layer();
  for (const auto& lot_plants : plants)
    for (const Plant& p : lot_plants) {
      const auto& c = catalogue.species[static_cast<std::size_t>(p.species)].colour;
      canvas.fill_circle(p.position, std::max(p.crown_radius, 0.3), {c[0], c[1], c[2]});
    }
  canvas.end_layer(0.6);
  const double dot = std::max(0.15, 1.2 / canvas.pixels_per_metre());
  for (const auto& lot_plants : plants)
    for (const Plant& p : lot_plants) canvas.fill_circle(p.position, dot, {30, 40, 30});

  // Footer: title, scale bar, legend.
  const int y0 = canvas.height() - footer;
  char line[256];
  std::snprintf(line, sizeof line, "%s%s%zu plants in %zu lots", options.title.c_str(),
                options.title.empty() ? "" : ": ", total, site.lots.size());
  canvas.text(24, y0 + 22, line, {20, 20, 20}, 16);
  const double bar_m = nice_length(world.width() / 5.0);
  const int bar_px = static_cast<int>(std::lround(bar_m * canvas.pixels_per_metre()));
  const int bx = canvas.width() - 24 - bar_px;
  canvas.fill_rect_px(bx, y0 + 14, bx + bar_px, y0 + 20, {20, 20, 20});
  std::snprintf(line, sizeof line, "%g m", bar_m);
  canvas.text(bx, y0 + 38, line, {20, 20, 20}, 13);
  int k = 0;
  const int col_w = std::max(180, (canvas.width() - 48) / 3);
  for (const auto& [s, n] : species_count) {
    if (static_cast<std::size_t>(k) == shown) {
      const int x = 24 + (k % 3) * col_w, y = y0 + 56 + (k / 3) * 26;
      std::snprintf(line, sizeof line, "and %zu more species", species_count.size() - shown);
      canvas.text(x + 20, y, line, {20, 20, 20}, 13);
      break;
    }
    const Species& sp = catalogue.species[static_cast<std::size_t>(s)];
    const int x = 24 + (k % 3) * col_w, y = y0 + 56 + (k / 3) * 26;
    canvas.fill_rect_px(x, y - 12, x + 14, y + 2, {sp.colour[0], sp.colour[1], sp.colour[2]});
    std::snprintf(line, sizeof line, "%s (%s) %zu", sp.name.c_str(), sp.tree ? "tree" : "shrub", n);
    canvas.text(x + 20, y, line, {20, 20, 20}, 13);
    ++k;
  }
  return canvas.encode_png();
}

}  // namespace gf::ppm
