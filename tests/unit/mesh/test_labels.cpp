// SPDX-License-Identifier: GPL-3.0-or-later
// Element labels: the labels CSV (mesh/labels.h), glTF extras.label in and out.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "../test_util.h"
#include "core/error.h"
#include "mesh/labels.h"
#include "mesh/read.h"
#include "mesh/write.h"

namespace fs = std::filesystem;
using namespace gf::mesh;

namespace {

// A unit box (12 triangles) at x0.
Element box(const std::string& name, double x0) {
  constexpr int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  Element e;
  e.name = name;
  for (int k = 0; k < 8; ++k) e.positions.push_back({x0 + (k & 1), double(k >> 1 & 1), double(k >> 2 & 1)});
  for (const auto& q : quads)
    for (int t : {q[0], q[1], q[2], q[0], q[2], q[3]}) e.triangles.push_back(static_cast<std::uint32_t>(t));
  return e;
}

Model model_of(const std::vector<std::string>& names) {
  Model m;
  for (std::size_t i = 0; i < names.size(); ++i) {
    m.elements.push_back(box(names[i], 2.0 * static_cast<double>(i)));
    m.elements.back().id = static_cast<std::uint32_t>(i);
  }
  return m;
}

// The InputError's "where: what" of apply_labels, or "" when it does not throw.
std::string error_of(const std::string& csv, const std::vector<std::string>& names = {"wall", "window"}) {
  Model m = model_of(names);
  try {
    apply_labels(m, csv, "labels.csv");
  } catch (const gf::InputError& e) {
    return e.where() + ": " + e.what();
  }
  return "";
}

using gf_test::shared_meshes;

}  // namespace

TEST(Labels, CsvLabelsElementsQuotedFieldsAndSplitParts) {
  Model m = model_of({"wall", "win#0", "win#1", "other", "a,b", "c#x"});
  m.elements[3].label = "FromGltf";
  const std::string csv =
      "\xEF\xBB\xBFgroup,label,source_id\r\n"
      "wall,WallSurface,1\r\n"
      "\r\n"
      "\"win\",Window,2\n"
      "\"a,b\",\"Say \"\"hi\"\"\",3\n"
      "c,Roof,4\n"
      "missing,Door,5\n";
  EXPECT_EQ(apply_labels(m, csv, "t.csv"), 4u);
  EXPECT_EQ(m.elements[0].label, "WallSurface");
  EXPECT_EQ(m.elements[1].label, "Window");  // "win#0" by its base name
  EXPECT_EQ(m.elements[2].label, "Window");
  EXPECT_EQ(m.elements[3].label, "FromGltf");  // no row: kept
  EXPECT_EQ(m.elements[4].label, "Say \"hi\"");
  EXPECT_EQ(m.elements[5].label, "");  // "#x" is no part number
}

TEST(Labels, IfcClassColumnWhenThereIsNoLabelColumn) {
  Model m = model_of({"IfcSlab_1", "IfcColumn_2"});
  EXPECT_EQ(apply_labels(
                m, "group,ifc_class,express_id,name\nIfcSlab_1,IfcSlab,1,Floor:x\nIfcColumn_2,IfcColumn,2,C:y\n", "t"),
            2u);
  EXPECT_EQ(m.elements[0].label, "IfcSlab");
  EXPECT_EQ(m.elements[1].label, "IfcColumn");
  Model both = model_of({"a", "b"});
  apply_labels(both, "ifc_class,group,label\nIfcWall,a,Wall\n", "t");
  EXPECT_EQ(both.elements[0].label, "Wall");  // `label` wins over `ifc_class`
}

TEST(Labels, BadLinesNameFileAndLine) {
  EXPECT_EQ(error_of("group,label\nwall,Wall\nwindow,Window,extra\n"), "labels.csv:3: 3 fields, the header has 2");
  EXPECT_EQ(error_of("group,label\n\"wall,Wall\n"), "labels.csv:2: unterminated quote");
  EXPECT_EQ(error_of("group,label\n\"wall\"x,Wall\n"), "labels.csv:2: text after a closing quote");
  EXPECT_EQ(error_of("name,label\nwall,Wall\n"), "labels.csv:1: no 'group' column in the header");
  EXPECT_EQ(error_of("group,kind\nwall,Wall\n"), "labels.csv:1: no 'label' or 'ifc_class' column in the header");
  EXPECT_EQ(error_of("group,label\nwall,Wall\nwall,Door\n"), "labels.csv:3: 'wall' is also on line 2");
  EXPECT_NE(error_of("").find("labels.csv:1: empty"), std::string::npos);
  EXPECT_EQ(error_of("group,label\nwall,Wall\n"), "");
}

TEST(Labels, CsvThatNamesNoElementIsAnError) {
  EXPECT_EQ(error_of("group,label\nroof,Roof\ndoor,Door\n"),
            "labels.csv: names none of the model's 2 elements (line 2: 'roof')");
  EXPECT_EQ(error_of("group,label\n"), "labels.csv: names none of the model's 2 elements (no rows)");
  Model m = model_of({"a"});
  EXPECT_THROW(apply_labels_csv(m, "/nonexistent/labels.csv"), gf::InputError);
}

TEST(Labels, GlbKeepsLabelsAndSplitPartsInheritThem) {
  Model m = model_of({"wall", "window", "plain"});
  m.elements[0].label = "WallSurface";
  m.elements[1].label = "Window";
  // Two boxes in one element: components split it into window#0, window#1.
  const Element second = box("x", 10);
  for (const auto& p : second.positions) m.elements[1].positions.push_back(p);
  for (auto t : second.triangles) m.elements[1].triangles.push_back(t + 8);
  const fs::path p = gf_test::temp_dir("labels") / "labels.glb";
  gf_test::write_bytes(p, write_glb(m));
  const Model g = read_model(p.string());
  ASSERT_EQ(g.elements.size(), 3u);
  EXPECT_EQ(g.elements[0].label, "WallSurface");
  EXPECT_EQ(g.elements[1].label, "Window");
  EXPECT_EQ(g.elements[2].label, "");
  const Model c = read_model(p.string(), ElementMode::components);
  ASSERT_EQ(c.elements.size(), 4u);
  EXPECT_EQ(c.elements[1].name, "window#0");
  EXPECT_EQ(c.elements[1].label, "Window");
  EXPECT_EQ(c.elements[2].name, "window#1");
  EXPECT_EQ(c.elements[2].label, "Window");
}

// The project's files: Ingolstadt's GLB carries the CSV's labels in its
// extras; the IFC duplex, split into components, is labelled by ifc_class.
TEST(Labels, SharedLabelFiles) {
  const fs::path dir = shared_meshes();
  if (!fs::exists(dir / "ingolstadt-lod3/4018257.obj") || !fs::exists(dir / "ifc-duplex/duplex.obj"))
    GTEST_SKIP() << "shared data not found at " << dir;
  Model obj = read_model((dir / "ingolstadt-lod3/4018257.obj").string());
  EXPECT_EQ(apply_labels_csv(obj, (dir / "ingolstadt-lod3/4018257.labels.csv").string()), obj.elements.size());
  const Model glb = read_model((dir / "ingolstadt-lod3/4018257.glb").string());
  ASSERT_EQ(glb.elements.size(), obj.elements.size());
  std::size_t windows = 0;
  for (std::size_t i = 0; i < obj.elements.size(); ++i) {
    EXPECT_EQ(glb.elements[i].label, obj.elements[i].label) << obj.elements[i].name;
    windows += obj.elements[i].label == "Window";
  }
  EXPECT_EQ(windows, 99u);

  Model duplex = read_model((dir / "ifc-duplex/duplex.obj").string(), ElementMode::components, Up::y);
  EXPECT_EQ(apply_labels_csv(duplex, (dir / "ifc-duplex/duplex.labels.csv").string()), duplex.elements.size());
  for (const Element& e : duplex.elements) EXPECT_EQ(e.label.rfind("Ifc", 0), 0u) << e.name << " " << e.label;
}
