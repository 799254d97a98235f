#include <gtest/gtest.h>

#include "../test_util.h"
#include "mask_quality.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/rng.h"
#include "coverage/coverage_map.h"
#include "coverage/pixel_classifier.h"
#include "coverage/raster.h"

namespace {

namespace fs = std::filesystem;
using namespace gf::coverage;

const fs::path kSource = fs::path(__FILE__).parent_path();
const fs::path kConfigs = kSource / "../../../configs";
const fs::path kShared = kSource / "../../../../shared/data/imagery";

using gf_test::temp_dir;
using gf_test::write_bytes;

// A scene of grey "pavement" with smooth green "lawn" blocks and rough
// dark-green "crowns"; truth = lawn and crowns.
LabelledImage synthetic_scene(int w, int h, std::uint64_t seed) {
  gf::Rng rng(seed);
  LabelledImage l;
  l.image.width = w, l.image.height = h, l.image.channels = 3;
  l.image.data.resize(static_cast<std::size_t>(w) * h * 3);
  l.truth.assign(static_cast<std::size_t>(w) * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool lawn = ((x / 24) + (y / 20)) % 3 == 0;
      const bool crown = !lawn && std::hypot((x % 32) - 16, (y % 32) - 16) < 7;
      float* p = &l.image.data[(static_cast<std::size_t>(y) * w + x) * 3];
      const float n = static_cast<float>(rng.uniform(-0.05, 0.05));
      if (crown) {
        const float t = static_cast<float>(rng.uniform(-0.15, 0.15));
        p[0] = 0.15f + t, p[1] = 0.35f + t, p[2] = 0.12f + t;
      } else if (lawn) {
        p[0] = 0.35f + n, p[1] = 0.55f + n, p[2] = 0.25f + n;
      } else {
        p[0] = 0.55f + n, p[1] = 0.53f + n, p[2] = 0.5f + n;
      }
      l.truth[static_cast<std::size_t>(y) * w + x] = lawn || crown;
    }
  return l;
}

TEST(PixelClassifier, LearnsSyntheticSceneReproducibly) {
  const std::vector<LabelledImage> train = {synthetic_scene(96, 80, 1), synthetic_scene(80, 96, 2)};
  PixelTrainOptions o;
  o.samples_per_class = 600;
  o.trees = 12;
  o.max_depth = 8;
  const CoverageModel a = train_pixel_classifier(train, o, 7);
  const CoverageModel b = train_pixel_classifier(train, o, 7);
  const LabelledImage test = synthetic_scene(100, 90, 3);
  ModelCoverageOptions c;
  c.open_radius = c.close_radius = 0;
  const CoverageResult ra = classify(a, test.image, c);
  const CoverageResult rb = classify(b, test.image, c);
  EXPECT_EQ(ra.index, rb.index);  // same seed, same forest
  EXPECT_GT(score_mask(ra.mask, test.truth).iou, 0.9);
  for (float p : ra.index) ASSERT_NEAR(p * o.trees, std::round(p * o.trees), 1e-4);  // vote shares of 12 trees
  for (float p : ra.index) ASSERT_TRUE(p >= 0.0f && p <= 1.0f);

  const fs::path dir = temp_dir("roundtrip");
  const fs::path file = dir / "m.yml.gz";
  a.save(file.string());
  EXPECT_FALSE(fs::exists(dir / ".partial-m.yml.gz"));
  const CoverageModel loaded = CoverageModel::load(file.string());
  EXPECT_FALSE(loaded.is_onnx());
  EXPECT_DOUBLE_EQ(loaded.threshold(), 0.5);
  EXPECT_EQ(classify(loaded, test.image, c).index, ra.index);

  // Wrong inputs.
  LabelledImage bad = train[0];
  bad.truth.pop_back();
  EXPECT_THROW(train_pixel_classifier({bad}, o, 7), gf::InputError);
  LabelledImage none = train[0];
  std::fill(none.truth.begin(), none.truth.end(), 0);
  EXPECT_THROW(train_pixel_classifier({none}, o, 7), gf::InputError);
  o.use_nir = true;
  EXPECT_THROW(train_pixel_classifier(train, o, 7), gf::InputError);
  fs::remove_all(dir);
}

TEST(PixelClassifier, BadModelFilesAreInputErrors) {
  const fs::path dir = temp_dir("bad");
  EXPECT_THROW(CoverageModel::load((dir / "missing.yml").string()), gf::InputError);
  write_bytes(dir / "junk.yml", "%YAML:1.0\nnot: [a model\n");
  EXPECT_THROW(CoverageModel::load((dir / "junk.yml").string()), gf::InputError);
  write_bytes(dir / "other.yml", "%YAML:1.0\n---\nformat: \"something else\"\nversion: 1\n");
  EXPECT_THROW(CoverageModel::load((dir / "other.yml").string()), gf::InputError);
  write_bytes(dir / "nothing.yml", "");
  EXPECT_THROW(CoverageModel::load((dir / "nothing.yml").string()), gf::InputError);
  write_bytes(dir / "junk.onnx", std::string("\x08\x07\x12\x03gf\x3a\xff\xff\xff\x0f garbage", 20));
  EXPECT_THROW(CoverageModel::load((dir / "junk.onnx").string()), gf::InputError);
  fs::remove_all(dir);
}

// ---- ONNX: a tiny network written byte by byte ---------------------------------

// Minimal protobuf encoder: varints and length-delimited fields.
struct Proto {
  std::string bytes;
  void key(int field, int wire) { varint_raw(static_cast<std::uint64_t>(field) << 3 | wire); }
  void varint_raw(std::uint64_t v) {
    while (v >= 0x80) bytes += static_cast<char>((v & 0x7f) | 0x80), v >>= 7;
    bytes += static_cast<char>(v);
  }
  Proto& varint(int field, std::int64_t v) {
    key(field, 0);
    varint_raw(static_cast<std::uint64_t>(v));
    return *this;
  }
  Proto& str(int field, const std::string& s) {
    key(field, 2);
    varint_raw(s.size());
    bytes += s;
    return *this;
  }
  Proto& msg(int field, const Proto& m) { return str(field, m.bytes); }
  Proto& packed_floats(int field, const std::vector<float>& v) {
    std::string raw(v.size() * 4, '\0');
    for (std::size_t i = 0; i < v.size(); ++i) std::memcpy(&raw[4 * i], &v[i], 4);  // little-endian hosts
    return str(field, raw);
  }
};

// onnx.proto field numbers: ModelProto{ir_version 1, producer_name 2, graph 7,
// opset_import 8}; GraphProto{node 1, name 2, initializer 5, input 11,
// output 12}; NodeProto{input 1, output 2, op_type 4, attribute 5};
// AttributeProto{name 1, ints 8, type 20 (INTS = 7)}; TensorProto{dims 1,
// data_type 2 (FLOAT = 1), float_data 4, name 8}; ValueInfoProto{name 1,
// type 2}; TypeProto{tensor_type 1}; Tensor{elem_type 1, shape 2};
// TensorShapeProto{dim 1}; Dimension{dim_value 1, dim_param 2}.
Proto tensor(const std::string& name, const std::vector<std::int64_t>& dims, const std::vector<float>& values) {
  Proto t;
  for (auto d : dims) t.varint(1, d);
  t.varint(2, 1);
  t.packed_floats(4, values);
  t.str(8, name);
  return t;
}

Proto value_info(const std::string& name, int channels) {
  Proto shape;
  shape.msg(1, Proto().varint(1, 1))
      .msg(1, Proto().varint(1, channels))
      .msg(1, Proto().str(2, "H"))
      .msg(1, Proto().str(2, "W"));
  Proto tensor_type;
  tensor_type.varint(1, 1).msg(2, shape);
  return Proto().str(1, name).msg(2, Proto().msg(1, tensor_type));
}

// A 1x1 convolution with `weights` (out_channels x 3) and zero bias, then
// Sigmoid when `sigmoid`.
std::string conv_model(const std::vector<float>& weights, bool sigmoid) {
  const int out_channels = static_cast<int>(weights.size() / 3);
  Proto kernel;
  kernel.str(1, "kernel_shape").varint(8, 1).varint(8, 1).varint(20, 7);
  Proto conv;
  conv.str(1, "x").str(1, "w").str(1, "b").str(2, sigmoid ? "z" : "y").str(4, "Conv").msg(5, kernel);
  Proto graph;
  graph.msg(1, conv);
  if (sigmoid) graph.msg(1, Proto().str(1, "z").str(2, "y").str(4, "Sigmoid"));
  graph.str(2, "exg");
  graph.msg(5, tensor("w", {out_channels, 3, 1, 1}, weights));
  graph.msg(5, tensor("b", {out_channels}, std::vector<float>(out_channels, 0.0f)));
  graph.msg(11, value_info("x", 3));
  graph.msg(12, value_info("y", out_channels));
  Proto model;
  model.varint(1, 7).str(2, "gestalt-forest test").msg(7, graph).msg(8, Proto().varint(2, 13));
  return model.bytes;
}

TEST(PixelClassifier, OnnxConvolutionComputesExcessGreen) {
  const fs::path dir = temp_dir("onnx");
  write_bytes(dir / "exg.onnx", conv_model({-1.0f, 2.0f, -1.0f}, true));
  write_bytes(dir / "exg2.onnx", conv_model({0.0f, 0.0f, 0.0f, -1.0f, 2.0f, -1.0f}, false));  // softmax of {0, exg}
  Raster im;
  im.width = 37, im.height = 23, im.channels = 3;
  gf::Rng rng(5);
  std::vector<std::uint8_t> expected;
  for (int i = 0; i < im.width * im.height; ++i) {
    float r, g, b, v;
    do {
      r = static_cast<float>(rng.uniform()), g = static_cast<float>(rng.uniform()),
      b = static_cast<float>(rng.uniform());
      v = 2 * g - r - b;
    } while (std::fabs(v) < 1e-3f);  // no ties at the threshold
    im.data.insert(im.data.end(), {r, g, b});
    expected.push_back(v > 0 ? 255 : 0);
  }
  ModelCoverageOptions o;
  o.open_radius = o.close_radius = 0;
  for (const char* name : {"exg.onnx", "exg2.onnx"}) {
    const CoverageModel m = CoverageModel::load((dir / name).string());
    EXPECT_TRUE(m.is_onnx());
    const CoverageResult r = classify(m, im, o);
    EXPECT_EQ(r.mask, expected) << name;
    const std::size_t k = 11;
    const float* p = &im.data[3 * k];
    EXPECT_NEAR(r.index[k], 1.0 / (1.0 + std::exp(-(2 * p[1] - p[0] - p[2]))), 1e-5) << name;
    o.tile_size = 16;  // tiles with reflected padding give the same pixels for a 1x1 kernel
    EXPECT_EQ(classify(m, im, o).mask, expected) << name;
    o.tile_size = 0;
  }
  fs::remove_all(dir);
}

// ---- Held-out quality of the shipped model -------------------------------------

using gf_test::Quality;

Quality evaluate(const CoverageModel& model, const std::vector<LabelledImage>& set, const char* name) {
  gf_test::QualityAccumulator acc;
  for (const LabelledImage& l : set) {
    const MaskScore s = acc.add(classify(model, l.image, {}).mask, l.truth);
    std::printf("  %-60s IoU %.3f  fraction %.3f (truth %.3f)\n", fs::path(l.image.path).filename().c_str(), s.iou,
                s.predicted_fraction, s.truth_fraction);
  }
  const Quality q = acc.result();
  std::printf(
      "%-7s pixel model, %zu held-out images: mean IoU %.3f  pooled IoU %.3f  mean |fraction error| %.3f  "
      "mean fraction error %+.3f\n",
      name, set.size(), q.mean_iou, q.pooled_iou, q.mean_abs_fraction_error, q.mean_fraction_error);
  return q;
}

// One model per data set (their labels disagree: Dubai's "Vegetation" is
// grass, palms and mangroves, Zurich's masks are trees only, grass is
// background). Splits, in configs/coverage-pixel-{train,heldout}-*.txt:
// Zurich trains on _00 and _11 and is scored on _05 and _19 (only 4 tiles
// are labelled); Dubai trains on the odd image parts of tiles 1, 3, 4, 6 and
// tile 8 part 004, and is scored on the 18 others (the even parts, 4 of
// them without vegetation, where IoU is 0 or 1, and tile 8 parts 001, 007).
Quality held_out(const std::string& set) {
  const CoverageModel model = CoverageModel::load((kConfigs / ("coverage-pixel-" + set + ".yml.gz")).string());
  const auto held = read_training_list((kConfigs / ("coverage-pixel-heldout-" + set + ".txt")).string());
  return evaluate(model, held, set.c_str());
}

TEST(PixelClassifierQuality, ZurichHeldOutTiles) {
  if (!fs::is_directory(kShared / "detectree-zurich")) GTEST_SKIP() << "shared data not found: " << kShared;
  const Quality q = held_out("zurich");
  EXPECT_GE(q.mean_iou, 0.37);                 // measured 0.391
  EXPECT_GE(q.pooled_iou, 0.39);               // 0.412
  EXPECT_LE(q.mean_abs_fraction_error, 0.16);  // 0.139
}

TEST(PixelClassifierQuality, DubaiHeldOutTiles) {
  if (!fs::is_directory(kShared / "dubai-aerial-hitl")) GTEST_SKIP() << "shared data not found: " << kShared;
  const Quality q = held_out("dubai");
  EXPECT_GE(q.mean_iou, 0.32);                 // measured 0.344
  EXPECT_GE(q.pooled_iou, 0.50);               // 0.526
  EXPECT_LE(q.mean_abs_fraction_error, 0.09);  // 0.075
}

}  // namespace
