// gestalt-group end to end: a synthetic facade written here, a real LoD3
// building from ../shared (skipped without it), broken inputs.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "cli_util.h"
#include "gestalt/groups_json.h"
#include "mesh/read.h"

namespace {

using cli::Json;

// A street of `count` facades like cli::facade_obj, 3 m apart (21 elements each).
std::string street_obj(int count) {
  std::ostringstream out;
  int base = 1;
  for (int f = 0; f < count; ++f) {
    const double x0 = 15.0 * f;
    cli::obj_box(out, base, "wall_" + std::to_string(f), x0, 0, 0, 12, 0.3, 10);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 5; ++c)
        cli::obj_box(out, base, "window_" + std::to_string(f) + "_" + std::to_string(r) + "_" + std::to_string(c),
                     x0 + 1.0 + 2.2 * c, -0.05, 1.0 + 2.3 * r, 1.0, 0.1, 1.2);
  }
  return out.str();
}

void check_required(const Json& j, const std::vector<std::string>& keys, const std::string& where) {
  ASSERT_TRUE(j.is_object()) << where;
  for (const auto& k : keys) EXPECT_TRUE(j.contains(k)) << where << " lacks " << k;
}

// The output against the schema's `required` lists (by hand, no schema library).
void check_schema(const Json& out) {
  const Json schema = cli::read_json(cli::config_dir() + "/gestalt-groups.schema.json");
  check_required(out, schema["required"], "output");
  const Json& props = schema["properties"];
  for (const auto& e : out["elements"]) check_required(e, props["elements"]["items"]["required"], "element");
  for (const char* key : {"groups", "candidates"})
    for (const auto& g : out[key]) {
      check_required(g, schema["$defs"]["group"]["required"], key);
      // The lattice fields are optional in the schema: present exactly for regularity groups.
      for (const char* lattice : {"step_u", "step_v", "cells"})
        EXPECT_EQ(g.contains(lattice), g["type"] == "regularity") << key << " " << lattice << " " << g.dump();
      for (const auto& [field, _] : g.items())
        EXPECT_TRUE(schema["$defs"]["group"]["properties"].contains(field)) << field;
    }
  check_required(out["parameters"], props["parameters"]["required"], "parameters");
  check_required(out["parameters"]["energy"], props["parameters"]["properties"]["energy"]["required"], "energy");
  check_required(out["generator"], props["generator"]["required"], "generator");
  EXPECT_EQ(out["generator"]["tool"], "gestalt-group");
}

}  // namespace

TEST(GestaltGroup, WindowGridIsOneRegularityGroupWithoutTheWall) {
  cli::TempDir tmp;
  cli::write_text(tmp.file("facade.obj"), cli::facade_obj());
  const auto r = cli::run_tool("gestalt-group",
                               {"-i", tmp.file("facade.obj"), "-o", tmp.file("g.json"), "--preview", tmp.file("g.png"),
                                "--views", "16", "--rays", "64"},
                               tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(tmp.file("g.png")));
  const Json out = cli::read_json(tmp.file("g.json"));
  check_schema(out);
  ASSERT_EQ(out["elements"].size(), 21u);
  std::set<std::uint32_t> windows;
  for (const auto& e : out["elements"])
    if (e["name"].get<std::string>().rfind("window", 0) == 0) windows.insert(e["id"].get<std::uint32_t>());
  ASSERT_EQ(windows.size(), 20u);
  int found = 0;
  for (const auto& g : out["groups"]) {
    const auto ids = g["elements"].get<std::vector<std::uint32_t>>();
    EXPECT_FALSE(std::binary_search(ids.begin(), ids.end(), 0u)) << "the wall is in group " << g["id"];
    if (std::set<std::uint32_t>(ids.begin(), ids.end()) == windows) {
      ++found;
      EXPECT_EQ(g["type"], "regularity");
      EXPECT_EQ(g["rows"].get<int>() * g["columns"].get<int>(), 20);
      EXPECT_EQ(g["order"].size(), 20u);
      // The lattice: 2.2 m along x between columns, 2.3 m up between rows,
      // and each window in its own cell (window_R_C in row R, column C).
      const auto u = g["step_u"].get<std::vector<double>>(), v = g["step_v"].get<std::vector<double>>();
      EXPECT_NEAR(u[0], 2.2, 1e-3) << g.dump();
      EXPECT_NEAR(u[1], 0.0, 1e-3);
      EXPECT_NEAR(v[2], 2.3, 1e-3) << g.dump();
      ASSERT_EQ(g["cells"].size(), 20u);
      for (std::size_t i = 0; i < 20; ++i) {
        const std::string name = out["elements"][g["order"][i].get<std::size_t>()]["name"];
        EXPECT_EQ(name, "window_" + std::to_string(g["cells"][i][0].get<int>()) + "_" +
                            std::to_string(g["cells"][i][1].get<int>()));
      }
    }
  }
  EXPECT_EQ(found, 1) << cli::read_text(tmp.file("g.json"));
  EXPECT_EQ(out["elements"][0]["group"], -1);
  // The library's reader takes the file back and finds it made from this model.
  const auto file = gf::gestalt::read_groups(tmp.file("g.json"));
  EXPECT_EQ(file.groups.size(), out["groups"].size());
  EXPECT_NO_THROW(
      gf::gestalt::check_groups_match_model(file, gf::mesh::read_model(tmp.file("facade.obj")), tmp.file("g.json")));
}

// --report and --explain: why the window grid won. Its terms add up, every
// member's runner-up is dearer than the grid, and dissolving it would cost.
TEST(GestaltGroup, ReportSaysWhyEachGroupWon) {
  cli::TempDir tmp;
  cli::write_text(tmp.file("facade.obj"), cli::facade_obj());
  const auto r = cli::run_tool("gestalt-group",
                               {"-i", tmp.file("facade.obj"), "-o", tmp.file("g.json"), "--report",
                                tmp.file("why.json"), "--explain", "0", "--views", "16", "--rays", "64"},
                               tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json groups = cli::read_json(tmp.file("g.json"))["groups"];
  const Json why = cli::read_json(tmp.file("why.json"));
  ASSERT_EQ(why["groups"].size(), groups.size());
  ASSERT_GE(groups.size(), 1u);
  const Json& e = why["energy"];
  EXPECT_NEAR(e["total"].get<double>(),
              e["data"].get<double>() + e["smoothness"].get<double>() + e["label_costs"].get<double>(), 1e-5);
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const Json& g = why["groups"][i];
    EXPECT_EQ(g["elements"], groups[i]["elements"]) << i;
    EXPECT_EQ(g["type"], groups[i]["type"]) << i;
    EXPECT_NEAR(g["dominance"].get<double>(), groups[i]["dominance"].get<double>(), 1e-6) << i;
    EXPECT_GT(g["h"].get<double>(), 0.0) << i;
    double d = 0;
    for (const auto& m : g["members"]) {
      d += m["D"].get<double>();
      ASSERT_TRUE(m.contains("runner_up")) << m.dump();  // its singleton at least
      EXPECT_GE(m["runner_up"]["D"].get<double>(), m["D"].get<double>()) << m.dump();
    }
    EXPECT_NEAR(d, g["D"].get<double>(), 1e-4) << i;
    const Json& x = g["dissolve"];
    EXPECT_GT(x["delta"].get<double>(), 0.0) << g.dump();
    EXPECT_NEAR(x["delta"].get<double>(),
                x["data"].get<double>() + x["smoothness"].get<double>() + x["label_costs"].get<double>(), 1e-5);
  }
  // The grid's 20 windows: splitting them pays the Potts weights inside it.
  EXPECT_EQ(why["groups"][0]["members"].size(), 20u);
  EXPECT_NEAR(why["groups"][0]["dissolve"]["smoothness"].get<double>(), why["groups"][0]["V_inside"].get<double>(),
              1e-5);
  EXPECT_NE(r.out.find("group 0: regularity, 20 members"), std::string::npos) << r.out;
  // The grid's runner-up is the similarity candidate of the same 20 windows.
  EXPECT_NE(r.out.find("runner-up: candidate"), std::string::npos) << r.out;
  EXPECT_EQ(why["groups"][0]["members"][0]["runner_up"]["label"]["type"], "similarity");
  // A group the model does not have: exit 1 and no file; --explain with -o -: exit 2.
  const auto bad = cli::run_tool(
      "gestalt-group",
      {"-i", tmp.file("facade.obj"), "-o", tmp.file("h.json"), "--explain", "7", "--views", "8", "--rays", "16"}, tmp);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("final groups"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(tmp.file("h.json")));
  EXPECT_EQ(cli::run_tool("gestalt-group", {"-i", tmp.file("facade.obj"), "-o", "-", "--explain", "0"}, tmp).code, 2);
}

// A y-up OBJ (the facade as IFC and AC3D exports hold it) without --up: read
// y up (-v says so and why), recorded as "y", grouped as with --up y given,
// and standing: the window rows step along z as in the z-up facade.
TEST(GestaltGroup, YUpObjWithoutUpIsReadYUp) {
  cli::TempDir tmp;
  cli::write_text(tmp.file("facade-y.obj"), cli::facade_obj_y_up());
  const std::vector<std::string> common{"-i", tmp.file("facade-y.obj"), "--views", "16", "--rays", "64"};
  auto run = [&](const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = common;
    args.insert(args.end(), {"-o", tmp.file(out)});
    args.insert(args.end(), extra.begin(), extra.end());
    return cli::run_tool("gestalt-group", args, tmp);
  };
  const auto a = run("auto.json", {"-v"});
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_NE(a.err.find("gestalt-group: up y (auto, score +"), std::string::npos) << a.err;
  const auto y = run("y.json", {"--up", "y"});
  ASSERT_EQ(y.code, 0) << y.err;
  EXPECT_EQ(y.err.find("auto"), std::string::npos) << y.err;
  const Json out = cli::read_json(tmp.file("auto.json"));
  check_schema(out);
  EXPECT_EQ(out["parameters"]["up"], "y");
  EXPECT_EQ(cli::without_generator_line(cli::read_text(tmp.file("auto.json"))),
            cli::without_generator_line(cli::read_text(tmp.file("y.json"))));
  int grids = 0;
  for (const auto& g : out["groups"])
    if (g["type"] == "regularity" && g["elements"].size() == 20u) {
      ++grids;
      EXPECT_NEAR(g["step_v"][2].get<double>(), 2.3, 1e-3) << g.dump();
    }
  EXPECT_EQ(grids, 1) << cli::read_text(tmp.file("auto.json"));
  // abstract reads the model back with the recorded axis; a groups file
  // that says "auto" is refused.
  const auto ab = cli::run_tool(
      "abstract", {"-i", tmp.file("facade-y.obj"), "-g", tmp.file("auto.json"), "-o", tmp.file("ab.obj")}, tmp);
  EXPECT_EQ(ab.code, 0) << ab.err;
  Json bad = out;
  bad["parameters"]["up"] = "auto";
  cli::write_text(tmp.file("bad.json"), bad.dump());
  const auto refused = cli::run_tool(
      "abstract", {"-i", tmp.file("facade-y.obj"), "-g", tmp.file("bad.json"), "-o", tmp.file("bad.obj")}, tmp);
  EXPECT_EQ(refused.code, 1) << refused.err;
  EXPECT_NE(refused.err.find("parameters.up"), std::string::npos) << refused.err;
  // Given, the axis is taken as it is, and recorded so.
  const auto z = run("z.json", {"--up", "z"});
  ASSERT_EQ(z.code, 0) << z.err;
  EXPECT_EQ(cli::read_json(tmp.file("z.json"))["parameters"]["up"], "z");
  // The z-up facade keeps the old default.
  cli::write_text(tmp.file("facade.obj"), cli::facade_obj());
  const auto f = cli::run_tool(
      "gestalt-group", {"-i", tmp.file("facade.obj"), "-o", tmp.file("f.json"), "--views", "8", "--rays", "16", "-v"},
      tmp);
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NE(f.err.find("gestalt-group: up z (auto"), std::string::npos) << f.err;
  EXPECT_EQ(cli::read_json(tmp.file("f.json"))["parameters"]["up"], "z");
}

// The real y-up file of the issue: the IFC duplex (8.2 m tall along y).
TEST(GestaltGroup, DuplexWithoutUpIsReadYUp) {
  const std::string model = cli::shared_data("meshes/ifc-duplex/duplex.obj");
  if (!std::filesystem::exists(model)) GTEST_SKIP() << "no shared data at " << model;
  cli::TempDir tmp;
  const auto a =
      cli::run_tool("gestalt-group", {"-i", model, "-o", tmp.file("a.json"), "--views", "8", "--rays", "16"}, tmp);
  ASSERT_EQ(a.code, 0) << a.err;
  const auto y = cli::run_tool(
      "gestalt-group", {"-i", model, "-o", tmp.file("y.json"), "--views", "8", "--rays", "16", "--up", "y"}, tmp);
  ASSERT_EQ(y.code, 0) << y.err;
  EXPECT_EQ(cli::read_json(tmp.file("a.json"))["parameters"]["up"], "y");
  EXPECT_EQ(cli::without_generator_line(cli::read_text(tmp.file("a.json"))),
            cli::without_generator_line(cli::read_text(tmp.file("y.json"))));
}

// glTF is y up whatever --up says; the groups file records the axis used.
TEST(GestaltGroup, GltfIsAlwaysYUp) {
  const std::string model = cli::shared_data("meshes/ingolstadt-lod3/4018257.glb");
  if (!std::filesystem::exists(model)) GTEST_SKIP() << "no shared data at " << model;
  cli::TempDir tmp;
  for (const char* up : {"auto", "y", "z"}) {
    const auto r = cli::run_tool(
        "gestalt-group",
        {"-i", model, "-o", tmp.file(std::string(up) + ".json"), "--views", "8", "--rays", "16", "--up", up, "-v"},
        tmp);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("(auto"), std::string::npos) << r.err;  // nothing guessed
    EXPECT_EQ(cli::read_json(tmp.file(std::string(up) + ".json"))["parameters"]["up"], "y") << up;
  }
  EXPECT_EQ(cli::without_generator_line(cli::read_text(tmp.file("auto.json"))),
            cli::without_generator_line(cli::read_text(tmp.file("z.json"))));
}

// Twenty facades in a row: each grid stays its own regularity group. (With
// t_p at 3 % of the street's diagonal, 9 m, each facade became one proximity
// group of wall and windows.)
TEST(GestaltGroup, StreetOfFacadesGivesOneGridPerFacade) {
  cli::TempDir tmp;
  cli::write_text(tmp.file("street.obj"), street_obj(20));
  const auto r = cli::run_tool(
      "gestalt-group", {"-i", tmp.file("street.obj"), "-o", tmp.file("g.json"), "--views", "16", "--rays", "64"}, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json out = cli::read_json(tmp.file("g.json"));
  ASSERT_EQ(out["elements"].size(), 20u * 21u);
  std::map<std::string, int> grid_of_facade;  // facade -> regularity groups holding exactly its 20 windows
  for (const auto& g : out["groups"]) {
    std::set<std::string> facades;
    bool windows_only = true;
    for (auto id : g["elements"].get<std::vector<std::size_t>>()) {
      const std::string name = out["elements"][id]["name"];
      windows_only = windows_only && name.rfind("window_", 0) == 0;
      facades.insert(name.substr(name.find('_') + 1, name.find('_', name.find('_') + 1) - name.find('_') - 1));
    }
    if (g["type"] == "regularity" && windows_only && facades.size() == 1 && g["elements"].size() == 20u)
      ++grid_of_facade[*facades.begin()];
  }
  EXPECT_EQ(grid_of_facade.size(), 20u) << cli::read_text(tmp.file("g.json")).substr(0, 4000);
}

TEST(GestaltGroup, IngolstadtWindowGroupsHoldOnlyWindowsAndOutputIsStable) {
  const std::string model = cli::shared_data("meshes/ingolstadt-lod3/4018257.obj");
  const std::string labels = cli::shared_data("meshes/ingolstadt-lod3/4018257.labels.csv");
  if (!std::filesystem::exists(model) || !std::filesystem::exists(labels)) GTEST_SKIP() << "no shared data";
  std::map<std::string, std::string> label_of;  // OBJ group name -> label
  {
    std::ifstream in(labels);
    std::string line;
    std::getline(in, line);  // group,label,...
    while (std::getline(in, line)) {
      const auto a = line.find(','), b = line.find(',', a + 1);
      label_of[line.substr(0, a)] = line.substr(a + 1, b - a - 1);
    }
  }
  cli::TempDir tmp;
  const auto r1 = cli::run_tool("gestalt-group", {"-i", model, "-o", tmp.file("a.json")}, tmp);
  ASSERT_EQ(r1.code, 0) << r1.err;
  const auto r2 = cli::run_tool("gestalt-group", {"-i", model, "-o", tmp.file("b.json")}, tmp);
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_EQ(cli::without_generator_line(cli::read_text(tmp.file("a.json"))),
            cli::without_generator_line(cli::read_text(tmp.file("b.json"))));
  const Json out = cli::read_json(tmp.file("a.json"));
  check_schema(out);
  EXPECT_NO_THROW(gf::gestalt::check_groups_match_model(gf::gestalt::read_groups(tmp.file("a.json")),
                                                        gf::mesh::read_model(model), tmp.file("a.json")));
  std::vector<std::string> label;
  for (const auto& e : out["elements"]) label.push_back(label_of.at(e["name"].get<std::string>()));
  int window_groups = 0, grouped_windows = 0;
  for (const auto& g : out["groups"]) {
    std::map<std::string, int> count;
    for (auto id : g["elements"].get<std::vector<std::size_t>>()) ++count[label.at(id)];
    if (!count.count("Window")) continue;
    ++window_groups;
    grouped_windows += count["Window"];
    for (const auto& [l, n] : count) EXPECT_EQ(l, "Window") << l << " x" << n << " in " << g.dump();
  }
  EXPECT_GE(window_groups, 1);
  EXPECT_GE(grouped_windows, 80);  // of 99
  // The window grid of a facade is one group: a 2D lattice, rows and columns
  // its two path families.
  int grids = 0;
  for (const auto& g : out["groups"])
    if (g["type"] == "regularity" && g["rows"].get<int>() >= 2 && g["columns"].get<int>() >= 2) {
      ++grids;
      for (auto id : g["elements"].get<std::vector<std::size_t>>()) EXPECT_EQ(label.at(id), "Window") << g.dump();
      EXPECT_GE(g["elements"].size(), 0.75 * g["rows"].get<int>() * g["columns"].get<int>()) << g.dump();
    }
  EXPECT_GE(grids, 1) << "no window grid found";
  std::printf("ingolstadt 4018257: %zu final groups, %d with windows, %d windows grouped\n", out["groups"].size(),
              window_groups, grouped_windows);
}

// The IFC steel frame (42 columns of five section types, 43 beams, walls,
// slabs): like sections group, unlike parts stay apart.
TEST(GestaltGroup, SteelFrameColumnsGroupBySectionAndUnlikePartsStayApart) {
  const std::string model = cli::shared_data("meshes/ifc-steel-frame/example.obj");
  const std::string labels = cli::shared_data("meshes/ifc-steel-frame/example.labels.csv");
  if (!std::filesystem::exists(model) || !std::filesystem::exists(labels)) GTEST_SKIP() << "no shared data";
  struct Part {
    std::string ifc_class, section;  // e.g. IfcColumn, "Concrete-Rectangular-Column:300x300"
  };
  std::map<std::string, Part> part_of;  // OBJ group name -> part
  {
    std::ifstream in(labels);
    std::string line;
    std::getline(in, line);  // group,ifc_class,express_id,global_id,name
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::stringstream ss(line);
      for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
      ASSERT_GE(f.size(), 5u) << line;
      const std::string name = f[4];
      part_of[f[0]] = {f[1], name.substr(0, name.rfind(':'))};  // the type without its instance number
    }
  }
  cli::TempDir tmp;
  const auto r = cli::run_tool("gestalt-group", {"-i", model, "-o", tmp.file("g.json"), "--up", "z"}, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json out = cli::read_json(tmp.file("g.json"));
  std::vector<Part> part;
  std::map<std::string, int> columns_of;  // section -> column count
  for (const auto& e : out["elements"]) {
    part.push_back(part_of.at(e["name"].get<std::string>()));
    if (part.back().ifc_class == "IfcColumn") ++columns_of[part.back().section];
  }
  ASSERT_EQ(part.size(), 115u);
  std::map<std::string, int> best_group_of;  // section -> most columns of it in one group
  for (const auto& g : out["groups"]) {
    if (g["type"] == "proximity") continue;  // proximity gathers unlike parts by design
    std::set<std::string> classes, column_sections;
    std::map<std::string, int> count;
    for (auto id : g["elements"].get<std::vector<std::size_t>>()) {
      classes.insert(part.at(id).ifc_class);
      if (part.at(id).ifc_class == "IfcColumn")
        column_sections.insert(part.at(id).section), ++count[part.at(id).section];
    }
    for (const auto& [a, b] : {std::pair{"IfcColumn", "IfcWallStandardCase"},
                               {"IfcColumn", "IfcSlab"},
                               {"IfcWallStandardCase", "IfcSlab"},
                               {"IfcBeam", "IfcWallStandardCase"}})
      EXPECT_FALSE(classes.count(a) && classes.count(b)) << a << " and " << b << " merged by " << g.dump();
    EXPECT_LE(column_sections.size(), 1u) << "columns of different sections in " << g.dump();
    for (const auto& [section, k] : count) best_group_of[section] = std::max(best_group_of[section], k);
  }
  for (const auto& [section, total] : columns_of) {
    std::printf("steel frame: %-40s %2d columns, %2d in its largest group\n", section.c_str(), total,
                best_group_of[section]);
    if (total >= 4) {
      EXPECT_GE(2 * best_group_of[section], total) << section << ": fewer than half in one group";
    }
  }
}

// --config changes the method settings (flags win over it); --camera makes
// dominance view-dependent: the window grid is dominant from the front and
// hidden from behind the wall.
TEST(GestaltGroup, ConfigAndCameraFiles) {
  cli::TempDir tmp;
  cli::write_text(tmp.file("facade.obj"), cli::facade_obj());
  cli::write_text(tmp.file("config.json"),
                  R"({"proximity": {"k": 8}, "energy": {"group_cost": 0.7}, "visibility": {"rays_per_element": 32}})");
  const auto r = cli::run_tool("gestalt-group",
                               {"-i", tmp.file("facade.obj"), "-o", tmp.file("g.json"), "--config",
                                tmp.file("config.json"), "--k", "5", "--views", "8"},
                               tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json p = cli::read_json(tmp.file("g.json"))["parameters"];
  EXPECT_EQ(p["k"], 5);  // the flag wins
  EXPECT_EQ(p["rays"], 32);
  EXPECT_EQ(p["views"], 8);
  EXPECT_DOUBLE_EQ(p["energy"]["group_cost"].get<double>(), 0.7);
  EXPECT_FALSE(p.contains("camera"));

  for (const char* bad :
       {R"({"energy": {"group_cots": 1}})", R"({"proximity": {"k": 0}})", R"({"extra": {}})", "[1]", "{not json"}) {
    cli::write_text(tmp.file("bad.json"), bad);
    const auto b = cli::run_tool(
        "gestalt-group",
        {"-i", tmp.file("facade.obj"), "-o", tmp.file("bad-out.json"), "--config", tmp.file("bad.json")}, tmp);
    EXPECT_EQ(b.code, 1) << bad << "\n" << b.err;
    EXPECT_NE(b.err.find("bad.json"), std::string::npos) << b.err;
    EXPECT_FALSE(std::filesystem::exists(tmp.file("bad-out.json"))) << bad;
  }

  // The windows stand on the wall's front (y < 0): a camera at y = -30 sees them.
  auto grid_dominance = [&](const std::string& camera) {
    cli::write_text(tmp.file("camera.json"), camera);
    const auto c = cli::run_tool(
        "gestalt-group",
        {"-i", tmp.file("facade.obj"), "-o", tmp.file("c.json"), "--camera", tmp.file("camera.json"), "--rays", "32"},
        tmp);
    EXPECT_EQ(c.code, 0) << c.err;
    const Json out = cli::read_json(tmp.file("c.json"));
    EXPECT_TRUE(out["parameters"].contains("camera"));
    double best = -1;
    for (const auto& g : out["candidates"])
      if (g["type"] == "regularity") best = std::max(best, g["dominance"].get<double>());
    return best;
  };
  const double front = grid_dominance(R"({"position": [6, -30, 5], "target": [6, 0, 5]})");
  const double back = grid_dominance(R"({"direction": [0, -1, 0]})");
  EXPECT_GT(front, 0.5);
  EXPECT_LT(back, 0.05);
  std::printf("window grid dominance: %.3f from the front, %.3f from behind the wall\n", front, back);
}

TEST(GestaltGroup, BadInputsExitOneWithoutOutput) {
  cli::TempDir tmp;
  std::ostringstream one;
  int base = 1;
  cli::obj_box(one, base, "only", 0, 0, 0, 1, 1, 1);
  cli::write_text(tmp.file("single.obj"), one.str());
  cli::write_text(tmp.file("empty.obj"), "# nothing\n");
  cli::write_text(tmp.file("nan.obj"),
                  "g a\nv 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\ng b\nv 0 0 1\nv 1 0 1\nv 0 1 1\nf 4 5 6\n");
  for (const std::string name : {"missing.obj", "empty.obj", "single.obj", "nan.obj"}) {
    const std::string out = tmp.file(name + ".json");
    const auto r = cli::run_tool("gestalt-group", {"-i", tmp.file(name), "-o", out}, tmp);
    EXPECT_EQ(r.code, 1) << name << ": " << r.err;
    EXPECT_NE(r.err.find("gestalt-group: error:"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << name;
  }
}

TEST(GestaltGroup, HelpExitsZero) {
  cli::TempDir tmp;
  const auto r = cli::run_tool("gestalt-group", {"--help"}, tmp);
  EXPECT_EQ(r.code, 0);
  for (const char* flag :
       {"--preview", "--elements", "--up", "--views", "--k", "--t-p", "--t-s", "--seed", "--no-visibility"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  EXPECT_NE(r.out.find("--up TEXT:{auto,y,z}=auto"), std::string::npos) << r.out;
}
