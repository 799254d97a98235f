// abstract end to end: gestalt-group's groups of a synthetic facade and of
// real models (bundled and ../shared, skipped without it) turned into
// abstracted models; broken inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "abstraction/geometry.h"
#include "abstraction/openings.h"
#include "abstraction/outside.h"
#include "cli_util.h"
#include "io/camera.h"
#include "mesh/read.h"

namespace {

using cli::Json;
namespace fs = std::filesystem;

// The OBJ's element blocks: "g name" line -> the block's text up to the next g.
std::map<std::string, std::string> obj_blocks(const std::string& text) {
  std::map<std::string, std::string> out;
  std::string name, block;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("g ", 0) == 0) {
      if (!name.empty()) out[name] = block;
      name = line.substr(2), block.clear();
    }
    if (!name.empty()) block += line + "\n";
  }
  if (!name.empty()) out[name] = block;
  return out;
}

struct Grouped {
  std::string model, groups;
};

Grouped group(const cli::TempDir& tmp, const std::string& model, std::vector<std::string> extra = {}) {
  Grouped g{model, tmp.file("groups.json")};
  std::vector<std::string> args{"-i", model, "-o", g.groups, "--views", "16", "--rays", "64"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = cli::run_tool("gestalt-group", args, tmp);
  EXPECT_EQ(r.code, 0) << r.err;
  return g;
}

std::size_t triangle_count(const std::string& model) {
  std::size_t n = 0;
  for (const auto& e : gf::mesh::read_model(model).elements) n += e.triangle_count();
  return n;
}

}  // namespace

TEST(Abstract, FacadeGridIsSummarizedAndUntouchedBlocksStayByteIdentical) {
  cli::TempDir tmp;
  cli::write_text(tmp.file("facade.obj"), cli::facade_obj());
  const Grouped g = group(tmp, tmp.file("facade.obj"));
  const Json groups = cli::read_json(g.groups);
  int grid = -1;
  for (const auto& gr : groups["groups"])
    if (gr["type"] == "regularity" && gr["elements"].size() == 20u) grid = gr["id"];
  ASSERT_GE(grid, 0) << cli::read_text(g.groups);
  ASSERT_TRUE(groups["groups"][grid].contains("cells"));

  // The unmodified model as the writer gives it (strength 0), and the grid's columns summarized to 3.
  const auto r0 =
      cli::run_tool("abstract", {"-i", g.model, "-g", g.groups, "-o", tmp.file("same.obj"), "--strength", "0"}, tmp);
  ASSERT_EQ(r0.code, 0) << r0.err;
  const auto r =
      cli::run_tool("abstract",
                    {"-i", g.model, "-g", g.groups, "-o", tmp.file("out.obj"), "--report", tmp.file("r.json"),
                     "--preview", tmp.file("p.png"), "--op", std::to_string(grid) + ":summary:k=3,dir=columns"},
                    tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(tmp.file("p.png")));
  const auto before = obj_blocks(cli::read_text(tmp.file("same.obj")));
  const auto after = obj_blocks(cli::read_text(tmp.file("out.obj")));
  EXPECT_EQ(before.size(), 21u);
  EXPECT_EQ(after.size(), 1u + 12u);  // the wall and 4 rows x 3
  ASSERT_TRUE(after.count("wall"));
  EXPECT_EQ(after.at("wall"), before.at("wall"));
  for (int i = 0; i < 12; ++i)
    EXPECT_TRUE(after.count("group-" + std::to_string(grid) + ".summary." + std::to_string(i))) << i;
  const Json rep = cli::read_json(tmp.file("r.json"));
  ASSERT_EQ(rep["operations"].size(), 1u);
  const Json& op = rep["operations"][0];
  EXPECT_EQ(op["operator"], "summary");
  EXPECT_EQ(op["parameters"]["k"], 3);
  EXPECT_EQ(op["parameters"]["n"], 5);
  EXPECT_EQ(op["sources"].size(), 20u);
  EXPECT_EQ(op["triangles_before"], 20 * 12);
  EXPECT_EQ(op["triangles_after"], 12 * 12);
  // The summary keeps the grid's extent along its rows: 1 .. 10.8 m.
  const auto m = gf::mesh::read_model(tmp.file("out.obj"));
  double lo = 1e9, hi = -1e9;
  for (const auto& e : m.elements)
    if (e.name.rfind("group-", 0) == 0)
      for (const auto& p : e.positions) lo = std::min(lo, p[0]), hi = std::max(hi, p[0]);
  EXPECT_NEAR(lo, 1.0, 1e-5);
  EXPECT_NEAR(hi, 10.8, 1e-5);
}

TEST(Abstract, AutomaticRunIsByteStableOnOneOrTwoThreadsAndWritesGlbWithExtras) {
  cli::TempDir tmp;
  cli::write_text(tmp.file("facade.obj"), cli::facade_obj());
  const Grouped g = group(tmp, tmp.file("facade.obj"));
  for (const char* name : {"a", "b"}) {
    const auto r =
        cli::run_tool("abstract",
                      {"-i", g.model, "-g", g.groups, "-o", tmp.file(std::string(name) + ".glb"), "--report",
                       tmp.file(std::string(name) + ".json"), "--threads", std::string(name) == "a" ? "1" : "2"},
                      tmp);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  EXPECT_EQ(cli::read_text(tmp.file("a.glb")), cli::read_text(tmp.file("b.glb")));
  EXPECT_EQ(cli::without_generator_line(cli::read_text(tmp.file("a.json"))),
            cli::without_generator_line(cli::read_text(tmp.file("b.json"))));
  const auto m = gf::mesh::read_model(tmp.file("a.glb"));
  EXPECT_LT(m.elements.size(), 21u);
  EXPECT_LE(triangle_count(tmp.file("a.glb")), 21u * 12u);
  // New nodes say what they stand for: the glTF JSON chunk holds their extras.
  const std::string glb = cli::read_text(tmp.file("a.glb"));
  EXPECT_NE(glb.find("\"operation\""), std::string::npos);
  EXPECT_NE(glb.find("\"sources\":[\"window_"), std::string::npos);
}

TEST(Abstract, BadInputExitsWithoutWritingAnything) {
  cli::TempDir tmp;
  cli::write_text(tmp.file("facade.obj"), cli::facade_obj());
  const Grouped g = group(tmp, tmp.file("facade.obj"));
  const Json groups = cli::read_json(g.groups);
  const std::string out = tmp.file("out.obj");
  auto run = [&](std::vector<std::string> args) { return cli::run_tool("abstract", args, tmp); };

  cli::write_text(tmp.file("broken.json"), "{\"elements\": [1, 2,");
  auto r = run({"-i", g.model, "-g", tmp.file("broken.json"), "-o", out});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("broken.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 1, column 20"), std::string::npos) << r.err;

  // Groups of another model: the windows moved by 1 mm.
  std::string moved = cli::facade_obj();
  moved.replace(moved.find("v 1 -0.05 1"), 11, "v 1.001 -0.05 1");
  cli::write_text(tmp.file("moved.obj"), moved);
  r = run({"-i", tmp.file("moved.obj"), "-g", g.groups, "-o", out});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("window_0_0"), std::string::npos) << r.err;

  r = run({"-i", g.model, "-g", g.groups, "-o", out, "--op", "999:box"});
  EXPECT_EQ(r.code, 1) << r.err;
  r = run({"-i", g.model, "-g", g.groups, "-o", out, "--op", "0:melt"});
  EXPECT_EQ(r.code, 2) << r.err;
  r = run({"-i", g.model, "-g", g.groups, "-o", tmp.file("out.stl")});
  EXPECT_EQ(r.code, 2) << r.err;
  r = run({"-i", g.model, "-g", g.groups, "-o", out, "--op", "0:box", "--op", "0:hull"});
  EXPECT_EQ(r.code, 2) << r.err;
  // An element in two groups.
  Json twice = groups;
  ASSERT_GE(twice["groups"].size(), 1u);
  Json extra = twice["groups"][0];
  extra["id"] = twice["groups"].size();
  twice["groups"].push_back(extra);
  cli::write_text(tmp.file("twice.json"), twice.dump());
  r = run({"-i", g.model, "-g", tmp.file("twice.json"), "-o", out});
  EXPECT_EQ(r.code, 1) << r.err;
  // Summarizing a group that is not regular.
  for (const auto& gr : groups["groups"])
    if (gr["type"] != "regularity") {
      r = run({"-i", g.model, "-g", g.groups, "-o", out, "--op", std::to_string(gr["id"].get<int>()) + ":summary"});
      EXPECT_EQ(r.code, 1) << r.err;
      EXPECT_NE(r.err.find("regularity"), std::string::npos) << r.err;
    }
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : tmp.entries()) EXPECT_EQ(e.find("out."), std::string::npos) << e;
}

// ---- real models --------------------------------------------------------------

namespace {

struct RealCase {
  std::string name, model;
  std::vector<std::string> group_args;  // extra gestalt-group flags (--up, --elements)
};

// The element blocks of an OBJ written by abstract, for the untouched check.
std::map<std::string, std::string> blocks_of_run(const cli::TempDir& tmp, const Grouped& g, const std::string& out,
                                                 std::vector<std::string> extra) {
  std::vector<std::string> args{"-i", g.model, "-g", g.groups, "-o", out};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = cli::run_tool("abstract", args, tmp);
  EXPECT_EQ(r.code, 0) << r.err;
  return obj_blocks(cli::read_text(out));
}

// Runs gestalt-group and abstract (automatic) on a real model and checks what
// any abstraction must keep: fewer elements and no more triangles, untouched
// elements byte for byte as the writer gives them, and no hole left open
// where a removed part sat.
void check_real_model(const RealCase& c) {
  SCOPED_TRACE(c.name);
  cli::TempDir tmp;
  const Grouped g = group(tmp, c.model, c.group_args);
  const auto same = blocks_of_run(tmp, g, tmp.file("same.obj"), {"--strength", "0"});
  const auto after = blocks_of_run(tmp, g, tmp.file("out.obj"), {"--report", tmp.file("r.json")});
  const Json rep = cli::read_json(tmp.file("r.json"));
  EXPECT_LT(rep["output"]["elements"].get<int>(), rep["input"]["elements"].get<int>());
  EXPECT_LE(rep["output"]["triangles"].get<int>(), rep["input"]["triangles"].get<int>());
  std::set<std::string> touched;
  int operations = 0;
  for (const auto& op : rep["operations"]) {
    if (op["operator"] == "none") continue;
    ++operations;
    for (const auto& s : op["sources"]) touched.insert(s.get<std::string>());
    for (const auto& h : op["hosts"]) touched.insert(h.get<std::string>());
    const std::string o = op["operator"];
    if (o != "summary" && o != "relief" && op["hosts"].empty()) {  // embracing: never more triangles than the members
      EXPECT_LE(op["triangles_after"].get<int>(), op["triangles_before"].get<int>()) << op.dump();
    }
  }
  EXPECT_GE(operations, 1);
  int untouched = 0;
  for (const auto& [name, block] : same) {
    if (touched.count(name)) continue;
    ASSERT_TRUE(after.count(name)) << name << " vanished without an operation";
    EXPECT_EQ(after.at(name), block) << name;
    ++untouched;
  }
  // Holes: every removed part that sat in a hole of the input has none in the output.
  const std::vector<std::string> up = [&] {
    std::vector<std::string> v;
    for (std::size_t i = 0; i + 1 < c.group_args.size(); ++i)
      if (c.group_args[i] == "--up") v.push_back(c.group_args[i + 1]);
    return v;
  }();
  const auto mode = std::find(c.group_args.begin(), c.group_args.end(), "components") != c.group_args.end()
                        ? gf::mesh::ElementMode::components
                        : gf::mesh::ElementMode::automatic;
  const auto in = gf::mesh::read_model(c.model, mode, up.empty() ? gf::mesh::Up::z : gf::mesh::parse_up(up[0]));
  const auto out = gf::mesh::read_model(tmp.file("out.obj"), gf::mesh::ElementMode::automatic,
                                        up.empty() ? gf::mesh::Up::z : gf::mesh::parse_up(up[0]));
  const gf::abstraction::OpeningIndex before(in, gf::abstraction::sky_side(in)),
      now(out, gf::abstraction::sky_side(out));
  int sat_in_holes = 0;
  for (const auto& e : in.elements) {
    if (!touched.count(e.name) || after.count(e.name)) continue;  // kept, or a host
    if (before.holes_of(e, {}).empty()) continue;
    ++sat_in_holes;
    EXPECT_TRUE(now.holes_of(e, {}).empty()) << "the hole of " << e.name << " is still open";
  }
  std::printf("%s: %d -> %d elements, %d -> %d triangles, %d operations, %d untouched, %d holes closed\n",
              c.name.c_str(), rep["input"]["elements"].get<int>(), rep["output"]["elements"].get<int>(),
              rep["input"]["triangles"].get<int>(), rep["output"]["triangles"].get<int>(), operations, untouched,
              sat_in_holes);
}

std::string shared_model(const std::string& rel) {
  const std::string p = cli::shared_data(rel);
  return fs::exists(p) ? p : "";
}

}  // namespace

TEST(AbstractReal, BundledIngolstadt4018257) {
  const std::string model = std::string(GF_SOURCE_DIR) + "/examples/data/ingolstadt-4018257/4018257.obj";
  check_real_model({"4018257", model, {}});
}

// The hole rule against the data's own count (SOURCES.md of the shared
// meshes): 47 of 4018257's 99 windows and all 54 of 4018115's sit in holes
// cut into their walls; the rest lie on the walls.
TEST(AbstractReal, WindowsInHolesMatchTheData) {
  std::vector<std::pair<std::string, int>> cases = {
      {std::string(GF_SOURCE_DIR) + "/examples/data/ingolstadt-4018257/4018257.obj", 47}};
  if (fs::exists(shared_model("meshes/ingolstadt-lod3/4018115.obj")))
    cases.push_back({shared_model("meshes/ingolstadt-lod3/4018115.obj"), 54});
  for (const auto& [path, expected] : cases) {
    const auto m = gf::mesh::read_model(path);
    const gf::abstraction::OpeningIndex index(m, gf::abstraction::sky_side(m));
    int in_holes = 0;
    for (const auto& e : m.elements)
      if (e.name.rfind("Window", 0) == 0 && !index.holes_of(e, {}).empty()) ++in_holes;
    EXPECT_EQ(in_holes, expected) << path;
  }
}

TEST(AbstractReal, SharedModels) {
  const std::vector<RealCase> cases = {
      {"4018115", shared_model("meshes/ingolstadt-lod3/4018115.obj"), {}},
      {"4018128", shared_model("meshes/ingolstadt-lod3/4018128.obj"), {}},
      {"duplex", shared_model("meshes/ifc-duplex/duplex.obj"), {"--up", "y"}},
      {"steel frame", shared_model("meshes/ifc-steel-frame/example.obj"), {"--up", "y"}},
      {"thousand islands north span",
       shared_model("meshes/bridge-thousand-islands/1000i-north-span.obj"),
       {"--up", "y", "--elements", "components"}},
      {"rotterdam", shared_model("meshes/cityjson-cjio/rotterdam_subset.obj"), {}},
  };
  int ran = 0;
  for (const auto& c : cases)
    if (!c.model.empty()) check_real_model(c), ++ran;
  if (ran == 0) GTEST_SKIP() << "no shared data (../shared/data/meshes)";
}

TEST(AbstractReal, IngolstadtGridSummarizedToKColumnsPerRow) {
  const std::string model = std::string(GF_SOURCE_DIR) + "/examples/data/ingolstadt-4018257/4018257.obj";
  cli::TempDir tmp;
  const Grouped g = group(tmp, model);
  const Json groups = cli::read_json(g.groups);
  int grid = -1, rows = 0;
  for (const auto& gr : groups["groups"])
    if (gr["type"] == "regularity" && gr["rows"].get<int>() >= 2 && gr["columns"].get<int>() >= 6) {
      grid = gr["id"], rows = 0;
      std::set<int> r;
      for (const auto& c : gr["cells"]) r.insert(c[0].get<int>());
      rows = static_cast<int>(r.size());
      break;
    }
  ASSERT_GE(grid, 0) << "no window grid";
  const auto r = cli::run_tool("abstract",
                               {"-i", model, "-g", g.groups, "-o", tmp.file("out.glb"), "--report", tmp.file("r.json"),
                                "--op", std::to_string(grid) + ":summary:k=3,dir=columns"},
                               tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json rep = cli::read_json(tmp.file("r.json"));
  ASSERT_EQ(rep["operations"].size(), 1u);
  EXPECT_EQ(rep["operations"][0]["results"].size(), static_cast<std::size_t>(3 * rows));
  // The exemplars keep their source's label and say where they came from.
  const auto m = gf::mesh::read_model(tmp.file("out.glb"));
  int exemplars = 0;
  for (const auto& e : m.elements)
    if (e.name.rfind("group-" + std::to_string(grid) + ".summary.", 0) == 0) ++exemplars;
  EXPECT_EQ(exemplars, 3 * rows);
}

TEST(Abstract, TransferSummarizesEveryLikeGrid) {
  // Three facades of cli::facade_obj, 15 m apart, and a fourth whose
  // windows are twice as wide (other shape: not like the first).
  std::ostringstream out;
  int base = 1;
  for (int f = 0; f < 4; ++f) {
    const double x0 = 15.0 * f, w = f == 3 ? 2.0 : 1.0;
    cli::obj_box(out, base, "wall_" + std::to_string(f), x0, 0, 0, 12, 0.3, 10);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 5; ++c)
        cli::obj_box(out, base, "window_" + std::to_string(f) + "_" + std::to_string(r) + "_" + std::to_string(c),
                     x0 + 0.6 + 2.2 * c, -0.05, 1.0 + 2.3 * r, w, 0.1, 1.2);
  }
  cli::TempDir tmp;
  cli::write_text(tmp.file("street.obj"), out.str());
  const Grouped g = group(tmp, tmp.file("street.obj"));
  const Json groups = cli::read_json(g.groups);
  int first = -1;
  for (const auto& gr : groups["groups"]) {
    const std::string name = groups["elements"][gr["elements"][0].get<int>()]["name"];
    if (gr["type"] == "regularity" && gr["elements"].size() == 20u && name.rfind("window_0_", 0) == 0) first = gr["id"];
  }
  ASSERT_GE(first, 0) << cli::read_text(g.groups);
  const auto r = cli::run_tool("abstract",
                               {"-i", g.model, "-g", g.groups, "-o", tmp.file("out.obj"), "--report",
                                tmp.file("r.json"), "--op", std::to_string(first) + ":summary:k=3", "--transfer"},
                               tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json rep = cli::read_json(tmp.file("r.json"));
  ASSERT_EQ(rep["operations"].size(), 3u) << rep.dump(1);
  std::set<std::string> facades;
  for (const auto& op : rep["operations"]) {
    EXPECT_EQ(op["operator"], "summary");
    EXPECT_EQ(op["results"].size(), 12u);
    const std::string s = op["sources"][0];
    facades.insert(s.substr(7, 1));  // window_F_...
  }
  EXPECT_EQ(facades, (std::set<std::string>{"0", "1", "2"}));  // not the wide-window facade 3
  EXPECT_EQ(rep["operations"][1]["transferred_from"], first);
  // --transfer needs an operation to transfer.
  EXPECT_EQ(cli::run_tool("abstract", {"-i", g.model, "-g", g.groups, "-o", tmp.file("x.obj"), "--transfer"}, tmp).code,
            2);
}

namespace {

void check_watertight(const std::string& model, std::vector<std::string> group_args) {
  cli::TempDir tmp;
  const Grouped g = group(tmp, model, group_args);
  const auto r = cli::run_tool("abstract",
                               {"-i", model, "-g", g.groups, "-o", tmp.file("print.glb"), "--report",
                                tmp.file("r.json"), "--print-scale", "200", "--min-feature", "0.8", "--watertight"},
                               tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json w = cli::read_json(tmp.file("r.json"))["print"]["watertight"];
  EXPECT_TRUE(w["passed"].get<bool>()) << w.dump();
  EXPECT_GE(w["thickness"].get<double>(), 0.9 * 0.16) << w.dump();
  const auto m = gf::mesh::read_model(tmp.file("print.glb"));
  ASSERT_EQ(m.elements.size(), 1u);
  gf::abstraction::TriangleMesh solid{m.elements[0].positions, m.elements[0].triangles};
  const auto check = gf::abstraction::check_mesh(solid);
  EXPECT_TRUE(check.closed && check.manifold && check.outward);
  EXPECT_GT(check.volume, 0);
}

}  // namespace

TEST(AbstractPrint, BundledIngolstadtWrapsIntoAPrintableSolid) {
  check_watertight(std::string(GF_SOURCE_DIR) + "/examples/data/ingolstadt-4018257/4018257.obj", {});
}

TEST(AbstractPrint, SteelFrameWrapsIntoAPrintableSolid) {
  const std::string model = cli::shared_data("meshes/ifc-steel-frame/example.obj");
  if (!fs::exists(model)) GTEST_SKIP() << "no shared data";
  check_watertight(model, {"--up", "y"});
}

TEST(AbstractPrint, MinimumFeatureNeedsAPrintScale) {
  cli::TempDir tmp;
  cli::write_text(tmp.file("facade.obj"), cli::facade_obj());
  const Grouped g = group(tmp, tmp.file("facade.obj"));
  const auto r =
      cli::run_tool("abstract", {"-i", g.model, "-g", g.groups, "-o", tmp.file("o.obj"), "--min-feature", "0.8"}, tmp);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(tmp.file("o.obj")));
}

TEST(AbstractCategory, ShopsKeepTheirWindowAreaRatioOn4018115) {
  const std::string model = cli::shared_data("meshes/ingolstadt-lod3/4018115.obj");
  const std::string labels = cli::shared_data("meshes/ingolstadt-lod3/4018115.labels.csv");
  if (!fs::exists(model) || !fs::exists(labels)) GTEST_SKIP() << "no shared data";
  cli::TempDir tmp;
  const Grouped g = group(tmp, model);
  double ratio[2] = {0, 0}, before = 0;
  for (int i = 0; i < 2; ++i) {
    std::vector<std::string> args{"-i",       model,  "-g",       g.groups,          "-o", tmp.file("o.glb"),
                                  "--labels", labels, "--report", tmp.file("r.json")};
    if (i == 1) args.insert(args.end(), {"--category", "BWS"});
    const auto r = cli::run_tool("abstract", args, tmp);
    ASSERT_EQ(r.code, 0) << r.err;
    const Json f = cli::read_json(tmp.file("r.json"))["features"];
    before = f["before"]["ground_upper_window_ratio"];
    ratio[i] = f["after"]["ground_upper_window_ratio"];
  }
  ASSERT_GT(before, 0);
  std::printf("4018115 ground/upper window-area ratio: before %.3f, free %.3f, BWS %.3f\n", before, ratio[0], ratio[1]);
  EXPECT_LE(std::abs(ratio[1] / before - 1), 0.2);
}

TEST(AbstractCategory, NeedsWindowLabels) {
  cli::TempDir tmp;
  cli::write_text(tmp.file("facade.obj"), cli::facade_obj());
  const Grouped g = group(tmp, tmp.file("facade.obj"));
  const auto r =
      cli::run_tool("abstract", {"-i", g.model, "-g", g.groups, "-o", tmp.file("o.obj"), "--category", "BWS"}, tmp);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("labels"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp.file("o.obj")));
}

// ---- strokes ----------------------------------------------------------------

namespace {

const Json kFacadeCamera = {
    {"position", {6.0, -30.0, 5.5}}, {"target", {6.0, 0.0, 5.5}}, {"fov", 40}, {"size", {800, 600}}};

std::array<double, 2> pixel_of(double x, double y, double z) {
  const gf::io::Camera cam = gf::io::parse_camera(kFacadeCamera, "camera");
  double px = 0, py = 0, depth = 0;
  EXPECT_TRUE(gf::io::project(cam, {x, y, z}, px, py, depth));
  return {px, py};
}

Json stroke(const std::vector<std::array<double, 2>>& points, double t0) {
  Json p = Json::array(), t = Json::array();
  for (std::size_t i = 0; i < points.size(); ++i) p.push_back({points[i][0], points[i][1]}), t.push_back(t0 + 0.05 * i);
  return {{"points", p}, {"t", t}};
}

int grid_group(const Json& groups) {
  for (const auto& gr : groups["groups"])
    if (gr["type"] == "regularity" && gr["elements"].size() == 20u) return gr["id"];
  return -1;
}

}  // namespace

TEST(AbstractStrokes, ALoopAroundTheWindowsEmbracesTheirGrid) {
  cli::TempDir tmp;
  cli::write_text(tmp.file("facade.obj"), cli::facade_obj());
  const Grouped g = group(tmp, tmp.file("facade.obj"));
  const int grid = grid_group(cli::read_json(g.groups));
  ASSERT_GE(grid, 0);
  // A loop just around the window grid (x 1..10.8, z 1..9.1), as a hand would draw it.
  std::vector<std::array<double, 2>> loop;
  for (int i = 0; i <= 40; ++i) {
    const double a = 2 * M_PI * i / 40;
    loop.push_back(pixel_of(5.9 + 5.4 * std::cos(a), -0.05, 5.05 + 4.6 * std::sin(a)));
  }
  cli::write_text(tmp.file("s.json"), Json{{"camera", kFacadeCamera}, {"strokes", {stroke(loop, 0)}}}.dump());
  const auto r = cli::run_tool("abstract",
                               {"-i", g.model, "-g", g.groups, "-o", tmp.file("o.obj"), "--report", tmp.file("r.json"),
                                "--strokes", tmp.file("s.json")},
                               tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json rep = cli::read_json(tmp.file("r.json"));
  EXPECT_EQ(rep["sketch"]["group"], "group-" + std::to_string(grid)) << rep["sketch"].dump(1);
  EXPECT_EQ(rep["sketch"]["operator"], "embrace");
  EXPECT_EQ(rep["sketch"]["sets"][0]["kind"], "closed");
  ASSERT_EQ(rep["operations"].size(), 1u);
  EXPECT_EQ(rep["operations"][0]["sources"].size(), 20u);
  EXPECT_GT(rep["sketch"]["ranking"][0]["f1"].get<double>(), 0.5);
}

TEST(AbstractStrokes, ThreeLinesOverTheGridGiveThreeColumns) {
  cli::TempDir tmp;
  cli::write_text(tmp.file("facade.obj"), cli::facade_obj());
  const Grouped g = group(tmp, tmp.file("facade.obj"));
  ASSERT_GE(grid_group(cli::read_json(g.groups)), 0);
  // Three vertical lines down the grid, two seconds apart: three sets.
  Json strokes = Json::array();
  for (int k = 0; k < 3; ++k) {
    const double x = 1.5 + 4.4 * k;
    strokes.push_back(stroke({pixel_of(x, -0.05, 9.0), pixel_of(x, -0.05, 5.0), pixel_of(x, -0.05, 1.1)}, 2.0 * k));
  }
  cli::write_text(tmp.file("s.json"), Json{{"camera", kFacadeCamera}, {"strokes", strokes}}.dump());
  const auto r = cli::run_tool("abstract",
                               {"-i", g.model, "-g", g.groups, "-o", tmp.file("o.obj"), "--report", tmp.file("r.json"),
                                "--strokes", tmp.file("s.json")},
                               tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json rep = cli::read_json(tmp.file("r.json"));
  EXPECT_EQ(rep["sketch"]["sets"].size(), 3u);
  EXPECT_EQ(rep["sketch"]["operator"], "summary") << rep["sketch"].dump(1);
  ASSERT_EQ(rep["operations"].size(), 1u);
  EXPECT_EQ(rep["operations"][0]["parameters"]["k"], 3);
  EXPECT_EQ(rep["operations"][0]["parameters"]["direction"], "columns");
  EXPECT_EQ(rep["operations"][0]["results"].size(), 12u);
}

TEST(AbstractStrokes, BadStrokesExitWithoutWriting) {
  cli::TempDir tmp;
  cli::write_text(tmp.file("facade.obj"), cli::facade_obj());
  const Grouped g = group(tmp, tmp.file("facade.obj"));
  const auto line = stroke({pixel_of(2, -0.05, 2), pixel_of(8, -0.05, 6)}, 0);
  const std::vector<std::pair<std::string, Json>> cases = {
      {"no camera", Json{{"strokes", {line}}}},
      {"one point", Json{{"camera", kFacadeCamera}, {"strokes", {stroke({pixel_of(2, -0.05, 2)}, 0)}}}},
      {"off the image", Json{{"camera", kFacadeCamera}, {"strokes", {stroke({{10, 10}, {900, 10}}, 0)}}}},
      {"times going back", Json{{"camera", kFacadeCamera},
                                {"strokes", {stroke({{10, 10}, {20, 10}}, 5), stroke({{10, 30}, {20, 30}}, 1)}}}},
      {"meeting no group",
       Json{{"camera", kFacadeCamera}, {"strokes", {stroke({{5, 5}, {60, 5}, {60, 40}, {5, 40}, {5, 6}}, 0)}}}},
  };
  for (const auto& [what, doc] : cases) {
    cli::write_text(tmp.file("s.json"), doc.dump());
    const auto r = cli::run_tool(
        "abstract", {"-i", g.model, "-g", g.groups, "-o", tmp.file("o.obj"), "--strokes", tmp.file("s.json")}, tmp);
    EXPECT_EQ(r.code, 1) << what << ": " << r.err;
    EXPECT_NE(r.err.find("s.json"), std::string::npos) << what << ": " << r.err;
    EXPECT_FALSE(fs::exists(tmp.file("o.obj"))) << what;
  }
}

TEST(AbstractStrokes, ALoopAroundEachIngolstadtGridSelectsIt) {
  const std::string model = std::string(GF_SOURCE_DIR) + "/examples/data/ingolstadt-4018257/4018257.obj";
  cli::TempDir tmp;
  const Grouped g = group(tmp, model);
  const Json groups = cli::read_json(g.groups);
  const auto m = gf::mesh::read_model(model);
  const auto front = gf::abstraction::sky_side(m);
  int tried = 0;
  for (const auto& gr : groups["groups"]) {
    if (gr["type"] != "regularity" || gr["elements"].size() < 10) continue;
    ++tried;
    // A camera 40 m in front of the grid, a loop around its projection.
    const auto members = gf::abstraction::gather_members(m, gr["elements"].get<std::vector<std::uint32_t>>());
    const auto n = gf::abstraction::outward_normal(members, front);
    const auto& c = members.pca.mean;
    const Json camera = {{"position", {c[0] + 40 * n[0], c[1] + 40 * n[1], c[2] + 40 * n[2] + 2}},
                         {"target", {c[0], c[1], c[2]}},
                         {"fov", 40},
                         {"size", {800, 600}}};
    const gf::io::Camera cam = gf::io::parse_camera(camera, "camera");
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const auto& p : members.soup.positions) {
      double x, y, d;
      ASSERT_TRUE(gf::io::project(cam, {p[0], p[1], p[2]}, x, y, d));
      x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    }
    std::vector<std::array<double, 2>> loop;
    for (int i = 0; i <= 40; ++i) {
      const double a = 2 * M_PI * i / 40;
      loop.push_back({std::clamp((x0 + x1) / 2 + 0.6 * (x1 - x0) * std::cos(a), 0.0, 800.0),
                      std::clamp((y0 + y1) / 2 + 0.6 * (y1 - y0) * std::sin(a), 0.0, 600.0)});
    }
    cli::write_text(tmp.file("s.json"), Json{{"camera", camera}, {"strokes", {stroke(loop, 0)}}}.dump());
    const auto r = cli::run_tool("abstract",
                                 {"-i", model, "-g", g.groups, "-o", tmp.file("o.glb"), "--report", tmp.file("r.json"),
                                  "--strokes", tmp.file("s.json")},
                                 tmp);
    ASSERT_EQ(r.code, 0) << r.err;
    const Json sk = cli::read_json(tmp.file("r.json"))["sketch"];
    EXPECT_EQ(sk["group"], "group-" + std::to_string(gr["id"].get<int>())) << sk.dump(1);
  }
  EXPECT_GE(tried, 2);
}

TEST(AbstractStrokes, AlternativesAreWrittenBesideTheOutput) {
  const std::string model = std::string(GF_SOURCE_DIR) + "/examples/data/ingolstadt-4018257/4018257.obj";
  cli::TempDir tmp;
  const Grouped g = group(tmp, model);
  // A loop over the whole front: several groups meet it.
  const Json camera = {
      {"position", {14.0, -30.0, 12.0}}, {"target", {16.0, 18.0, 8.0}}, {"fov", 50}, {"size", {800, 600}}};
  std::vector<std::array<double, 2>> loop;
  for (int i = 0; i <= 40; ++i)
    loop.push_back({400 + 330 * std::cos(2 * M_PI * i / 40), 300 + 230 * std::sin(2 * M_PI * i / 40)});
  cli::write_text(tmp.file("s.json"), Json{{"camera", camera}, {"strokes", {stroke(loop, 0)}}}.dump());
  const auto r = cli::run_tool("abstract",
                               {"-i", model, "-g", g.groups, "-o", tmp.file("o.glb"), "--report", tmp.file("r.json"),
                                "--strokes", tmp.file("s.json"), "--alternatives", "2"},
                               tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json sk = cli::read_json(tmp.file("r.json"))["sketch"];
  ASSERT_GE(sk["ranking"].size(), 2u) << sk.dump(1);
  ASSERT_GE(sk["alternatives"].size(), 1u);
  int written = 0;
  for (const auto& a : sk["alternatives"]) {
    if (a["model"].is_null()) continue;
    ++written;
    EXPECT_TRUE(fs::exists(a["model"].get<std::string>())) << a.dump();
  }
  EXPECT_GE(written, 1) << sk.dump(1);
  EXPECT_FALSE(fs::exists(tmp.file("o.alt3.glb")));
}
