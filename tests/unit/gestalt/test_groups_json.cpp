// SPDX-License-Identifier: GPL-3.0-or-later
// The groups file (gestalt/groups_json.h): group_model -> document -> bytes
// -> parse_groups gives the groups back; every broken file is refused with
// a message that says where.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "gestalt/grouping.h"
#include "gestalt/groups_json.h"
#include "gestalt/synthetic_scenes.h"
#include "mesh/vec3.h"

namespace gs = gf::gestalt;
using Json = nlohmann::json;

namespace {

struct Fixture {
  gs::SyntheticScene scene;
  gs::Grouping grouping;
  Json doc;
};

// A synthetic facade (window grid, shop windows), grouped once for all tests.
const Fixture& facade() {
  static const Fixture f = [] {
    Fixture x;
    x.scene = gs::synthetic_scene(gs::SceneKind::facade, 3);
    for (auto& e : x.scene.model.elements) e.name = "e" + std::to_string(e.id);
    gs::GroupingOptions o;
    o.settings.visibility.views = 8;
    o.settings.visibility.rays_per_element = 32;
    o.seed = 5;
    gf::Progress progress;
    x.grouping = gs::group_model(x.scene.model, o, progress);
    gs::GroupsDocumentInfo info;
    info.version = "test";
    info.args = "-i facade.obj";
    info.seed = 5;
    x.doc = gs::groups_document(x.scene.model, x.grouping, info);
    return x;
  }();
  return f;
}

// The message ("where: what") parse_groups gives for `doc`, "" when it accepts it.
std::string parse_error(const std::string& text) {
  try {
    gs::parse_groups(text, "g.json");
  } catch (const gf::InputError& e) {
    return e.where() + ": " + e.what();
  }
  return "";
}
std::string parse_error(const Json& doc) { return parse_error(gs::dump_groups(doc)); }

std::string match_error(const gf::mesh::Model& model) {
  const gs::GroupsFile file = gs::parse_groups(gs::dump_groups(facade().doc), "g.json");
  try {
    gs::check_groups_match_model(file, model, "g.json");
  } catch (const gf::InputError& e) {
    return e.where() + ": " + e.what();
  }
  return "";
}

int first_regularity(const Json& list) {
  for (std::size_t i = 0; i < list.size(); ++i)
    if (list[i]["type"] == "regularity") return static_cast<int>(i);
  return -1;
}

}  // namespace

TEST(GroupsJson, RoundTripGivesTheSameGroups) {
  const Fixture& f = facade();
  const gs::Grouping& g = f.grouping;
  ASSERT_GE(g.groups.size(), 2u);
  const std::string bytes = gs::dump_groups(f.doc);
  EXPECT_EQ(bytes, gs::dump_groups(gs::groups_document(f.scene.model, g,
                                                       {"auto", "z", "gestalt-group", "test", "-i facade.obj", 5})));
  const gs::GroupsFile file = gs::parse_groups(bytes, "g.json");
  EXPECT_NO_THROW(gs::check_groups_match_model(file, f.scene.model, "g.json"));

  ASSERT_EQ(file.elements.size(), f.scene.model.elements.size());
  for (std::size_t e = 0; e < file.elements.size(); ++e) {
    EXPECT_EQ(file.elements[e].name, f.scene.model.elements[e].name);
    EXPECT_EQ(file.elements[e].group, g.group_of[e]);
    EXPECT_NEAR(file.elements[e].visibility, g.element_visibility[e], 1e-6);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(file.elements[e].centroid[k], g.descriptors[e].centroid[k], 1e-6);
  }
  ASSERT_EQ(file.groups.size(), g.groups.size());
  for (std::size_t k = 0; k < g.groups.size(); ++k) {
    const gs::GroupsEntry& r = file.groups[k];
    const gs::CandidateGroup& c = g.candidates[g.groups[k].candidate];
    EXPECT_EQ(r.candidate, g.groups[k].candidate);
    EXPECT_EQ(r.elements, g.groups[k].elements);
    EXPECT_EQ(r.type, c.type);
    EXPECT_NEAR(r.dominance, g.group_dominance[k], 1e-6);
    EXPECT_NEAR(r.cost, g.groups[k].cost, 1e-6);
    EXPECT_EQ(r.has_lattice, c.type == gs::GroupType::regularity);
  }
  ASSERT_EQ(file.candidates.size(), g.candidates.size());
  int lattices = 0;
  for (std::size_t k = 0; k < g.candidates.size(); ++k) {
    const gs::GroupsEntry& r = file.candidates[k];
    const gs::CandidateGroup& c = g.candidates[k];
    EXPECT_EQ(r.elements, c.elements);
    EXPECT_EQ(r.order, c.order);
    EXPECT_EQ(r.rows, c.rows);
    EXPECT_EQ(r.columns, c.columns);
    EXPECT_EQ(r.cells, c.cells);
    if (c.type != gs::GroupType::regularity) continue;
    ++lattices;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(r.step_u[a], c.step_u[a], 1e-6);
    // The cells are the lattice: centroid - column u - row v is the same point for every member.
    const bool upright = c.columns == 1 && c.rows > 1 && gf::mesh::norm(c.step_v) == 0;
    gf::mesh::Vec3 origin{};
    for (std::size_t i = 0; i < c.order.size(); ++i) {
      const auto [row, col] = c.cells[i];
      EXPECT_TRUE(row >= 0 && row < c.rows && col >= 0 && col < c.columns);
      const gf::mesh::Vec3 at = upright ? gf::mesh::scale(c.step_u, row)
                                        : gf::mesh::add(gf::mesh::scale(c.step_u, col), gf::mesh::scale(c.step_v, row));
      const gf::mesh::Vec3 o = gf::mesh::sub(g.descriptors[c.order[i]].centroid, at);
      if (i == 0) origin = o;
      EXPECT_LT(gf::mesh::norm(gf::mesh::sub(o, origin)), 0.25 * gf::mesh::norm(c.step_u)) << "candidate " << k;
    }
  }
  EXPECT_GE(lattices, 1);
  EXPECT_EQ(file.parameters.elements, "auto");
  EXPECT_NEAR(file.parameters.t_p, g.t_p, 1e-6);
  EXPECT_FALSE(file.parameters.has_camera);
}

TEST(GroupsJson, NotJsonNamesThePlace) {
  const std::string e = parse_error(std::string("{\"elements\": [1,,"));
  EXPECT_NE(e.find("g.json: invalid JSON: parse error at line 1, column 17"), std::string::npos) << e;
  const std::string deep = parse_error(std::string(100000, '[') + std::string(100000, ']'));
  EXPECT_NE(deep.find("g.json: JSON nested deeper than 256 levels"), std::string::npos) << deep;
  EXPECT_NE(parse_error(std::string("[]")).find("expected a JSON object"), std::string::npos);
}

TEST(GroupsJson, SchemaViolationsAreRefused) {
  const Json& doc = facade().doc;
  ASSERT_EQ(parse_error(doc), "");
  const int reg = first_regularity(doc["groups"]);
  ASSERT_GE(reg, 0);
  auto broken = [&](auto change) {
    Json d = doc;
    change(d);
    return parse_error(d);
  };
  // An element in two final groups.
  EXPECT_NE(broken([&](Json& d) {
              Json copy = d["groups"][0];
              copy["id"] = d["groups"].size();
              d["groups"].push_back(copy);
            }).find("is in two final groups"),
            std::string::npos);
  // A group of one.
  const std::string one = broken([&](Json& d) {
    Json& g = d["candidates"][0];
    g["elements"] = Json::array({g["elements"][0]});
    g["order"] = Json::array();
    g.erase("cells");
    g.erase("step_u");
    g.erase("step_v");
  });
  EXPECT_NE(one.find("candidates[0]: a group needs at least 2 elements, has 1"), std::string::npos) << one;
  // An order that is not a permutation of the elements.
  const std::string order = broken([&](Json& d) {
    Json& o = d["groups"][reg]["order"];
    o[1] = o[0];
  });
  EXPECT_EQ(order, "g.json: groups[" + std::to_string(reg) + "].order: not a permutation of the group's elements");
  // An element id out of range.
  EXPECT_NE(broken([&](Json& d) { d["candidates"][0]["elements"].push_back(d["elements"].size()); }).find("is outside"),
            std::string::npos);
  // An element's group that the groups do not list it in.
  const std::uint32_t member = doc["groups"][0]["elements"][0];
  EXPECT_NE(broken([&](Json& d) { d["elements"][member]["group"] = -1; }).find("groups[0] lists it"),
            std::string::npos);
  // Missing and wrongly typed fields.
  EXPECT_NE(broken([&](Json& d) { d["candidates"][1].erase("cost"); }).find("candidates[1]: missing \"cost\""),
            std::string::npos);
  EXPECT_NE(broken([&](Json& d) { d["elements"][2]["name"] = 7; }).find("elements[2].name: expected a string"),
            std::string::npos);
  EXPECT_NE(broken([&](Json& d) { d.erase("parameters"); }).find("missing \"parameters\""), std::string::npos);
  EXPECT_NE(broken([&](Json& d) { d["groups"][reg]["cells"].erase(0); }).find("cells for"), std::string::npos);
  EXPECT_NE(broken([&](Json& d) { d["groups"][reg]["type"] = "symmetry"; }).find("is not proximity"),
            std::string::npos);
  // "region" is a flag of similarity groups only.
  EXPECT_NE(broken([&](Json& d) { d["groups"][reg]["region"] = true; }).find("only similarity groups have a region"),
            std::string::npos);
  EXPECT_NE(broken([&](Json& d) { d["groups"][reg]["region"] = 1; }).find("region: expected true or false"),
            std::string::npos);
  // Files from before the lattice fields are still read.
  EXPECT_EQ(broken([&](Json& d) {
              for (const char* key : {"groups", "candidates"})
                for (Json& g : d[key]) g.erase("cells"), g.erase("step_u"), g.erase("step_v");
            }),
            "");
}

TEST(GroupsJson, FileMustMatchTheModel) {
  const gf::mesh::Model& model = facade().scene.model;
  EXPECT_EQ(match_error(model), "");
  gf::mesh::Model renamed = model;
  renamed.elements[3].name = "door";
  EXPECT_EQ(match_error(renamed), "g.json: element 3 is 'e3' here, 'door' in " + model.source);
  gf::mesh::Model moved = model, nudged = model;
  for (auto& p : moved.elements[4].positions) p[0] += 1e-3;
  for (auto& p : nudged.elements[4].positions) p[0] += 1e-5;
  EXPECT_NE(match_error(moved).find("element 4 ('e4'): its centroid is 0.001 m from"), std::string::npos)
      << match_error(moved);
  EXPECT_EQ(match_error(nudged), "");
  gf::mesh::Model fewer = model;
  fewer.elements.pop_back();
  EXPECT_NE(match_error(fewer).find("not made from this model"), std::string::npos);
}
