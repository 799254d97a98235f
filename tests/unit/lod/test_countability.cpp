// SPDX-License-Identifier: GPL-3.0-or-later
// Countability against known answers: a 4 x 5 window facade counts 20, 12
// after its columns are summarized to 3, 4 after its rows are embraced, and
// 1 (not countable) once the whole grid is one box.
#include <gtest/gtest.h>

#include <string>

#include "../gestalt/boxes.h"
#include "core/paths.h"
#include "io/geojson.h"
#include "lod/countability.h"

namespace {

using gf::mesh::Element;
using gf::mesh::Model;

gf::abstraction::CategoryRules rules() {
  const std::string path = gf::config_file("building-categories.json");
  return gf::abstraction::parse_category_rules(gf::io::read_json_file(path), path);
}

Element labelled(Element e, const std::string& label) {
  e.label = label;
  return e;
}

// A 12 x 10 m wall (front face y = 0, the building behind it at +y) with
// windows of w x 1.2 m, 5 cm in front, at the given column x positions, 4
// rows 2.3 m apart, and a back wall so the building has a centre behind.
Model facade(const std::vector<double>& xs, double w) {
  Model m;
  m.elements.push_back(labelled(gestalt_test::box({0, 0, 0}, {12, 0.3, 10}), "WallSurface"));
  m.elements.push_back(labelled(gestalt_test::box({0, 8, 0}, {12, 0.3, 10}), "WallSurface"));
  for (int r = 0; r < 4; ++r)
    for (const double x : xs)
      m.elements.push_back(labelled(gestalt_test::box({x, -0.05, 1.0 + 2.3 * r}, {w, 0.05, 1.2}), "Window"));
  for (std::uint32_t i = 0; i < m.elements.size(); ++i)
    m.elements[i].id = i, m.elements[i].name = "e" + std::to_string(i);
  return m;
}

}  // namespace

TEST(Countability, AWindowGridCountsItsWindowsAndItsSummariesAndRows) {
  const auto r = rules();
  const Model level0 = facade({1.0, 3.2, 5.4, 7.6, 9.8}, 1.0);
  const std::vector<gf::lod::CountGroup> groups = gf::lod::count_groups(level0, r);
  ASSERT_EQ(groups.size(), 1u);  // the front wall's windows; the back wall has none
  EXPECT_EQ(groups[0].elements.size(), 20u);
  EXPECT_EQ(groups[0].count0, 20);
  EXPECT_LT(groups[0].normal[1], -0.99);  // outward: toward -y
  const gf::lod::Count same = gf::lod::count_in(level0, groups[0], r);
  EXPECT_EQ(same.count, 20);
  EXPECT_TRUE(same.countable);
  EXPECT_LT(same.cv, 0.15);  // pixel rounding of windows about 8 px across
  // Columns summarized to 3 (wider exemplars keeping the extent): 12.
  const gf::lod::Count summary = gf::lod::count_in(facade({1.0, 4.6, 8.2}, 2.0), groups[0], r);
  EXPECT_EQ(summary.count, 12);
  EXPECT_TRUE(summary.countable);
  // Rows embraced: one box per row, 4.
  const gf::lod::Count rows = gf::lod::count_in(facade({1.0}, 9.8), groups[0], r);
  EXPECT_EQ(rows.count, 4);
  EXPECT_TRUE(rows.countable);
  // The whole grid one box: 1, not countable; no windows left: 0.
  Model one = facade({}, 1.0);
  one.elements.push_back(labelled(gestalt_test::box({1.0, -0.05, 1.0}, {9.8, 0.05, 7.1}), "Window"));
  const gf::lod::Count box = gf::lod::count_in(one, groups[0], r);
  EXPECT_EQ(box.count, 1);
  EXPECT_FALSE(box.countable);
  EXPECT_EQ(gf::lod::count_in(facade({}, 1.0), groups[0], r).count, 0);
  // Windows of very different sizes are no countable row: areas unlike.
  Model mixed = facade({1.0, 3.2}, 1.0);
  mixed.elements.push_back(labelled(gestalt_test::box({5.0, -0.05, 1.0}, {6.5, 0.05, 7.1}), "Window"));
  const gf::lod::Count unlike = gf::lod::count_in(mixed, groups[0], r);
  EXPECT_GT(unlike.cv, 0.5);
  EXPECT_FALSE(unlike.countable);
}

TEST(Countability, NoLabelsNoGroups) {
  Model m = facade({1.0, 3.2, 5.4}, 1.0);
  for (auto& e : m.elements) e.label.clear();
  EXPECT_TRUE(gf::lod::count_groups(m, rules()).empty());
}
