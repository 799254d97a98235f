// coverage-infer --model / --train-pixels through the binary.
#include <gtest/gtest.h>

#include "cli_util.h"

namespace {

using cli::TempDir;

std::string zurich(const std::string& rel) { return cli::shared_data("imagery/detectree-zurich/" + rel); }

TEST(CoverageInferModel, CorruptModelIsExitOneWithoutOutput) {
  if (!cli::fs::exists(zurich("img/1091-322_05.tif"))) GTEST_SKIP() << "shared data not found";
  TempDir dir;
  for (const char* name : {"bad.onnx", "bad.yml.gz", "bad.yml"}) {
    cli::write_text(dir.file(name), "not a model at all");
    const cli::RunResult r =
        cli::run_tool("coverage-infer",
                      {"-i", zurich("img/1091-322_05.tif"), "-o", dir.file("cov.png"), "--model", dir.file(name)}, dir);
    EXPECT_EQ(r.code, 1) << r.command << "\n" << r.err;
    EXPECT_NE(r.err.find("does not load"), std::string::npos) << r.err;
    EXPECT_FALSE(cli::fs::exists(dir.file("cov.png"))) << name;
  }
}

TEST(CoverageInferModel, ShippedPixelModelMapsAndScores) {
  if (!cli::fs::exists(zurich("img/1091-322_05.tif"))) GTEST_SKIP() << "shared data not found";
  TempDir dir;
  const cli::RunResult r = cli::run_tool(
      "coverage-infer",
      {"-i", zurich("img/1091-322_05.tif"), "-o", dir.file("cov.png"), "--model",
       cli::config_dir() + "/coverage-pixel-zurich.yml.gz", "--truth", zurich("response_img/1091-322_05.tif")},
      dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(cli::fs::exists(dir.file("cov.png")));
  const cli::Json j = cli::Json::parse(r.out);
  EXPECT_EQ(j["index"], "model");
  EXPECT_GT(j["iou"].get<double>(), 0.3);
}

TEST(CoverageInferModel, TrainPixelsIsReproducibleFromTheSeed) {
  if (!cli::fs::exists(zurich("img/1091-322_00.tif"))) GTEST_SKIP() << "shared data not found";
  TempDir dir;
  cli::write_text(dir.file("list.txt"), "# image mask\n" + zurich("img/1091-322_00.tif") + " " +
                                            zurich("response_img/1091-322_00.tif") + "\n");
  for (const char* out : {"a.yml", "b.yml"}) {
    const cli::RunResult r =
        cli::run_tool("coverage-infer", {"--train-pixels", dir.file("list.txt"), "--model-out", dir.file(out)}, dir);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  EXPECT_EQ(cli::read_text(dir.file("a.yml")), cli::read_text(dir.file("b.yml")));
  const cli::RunResult bad = cli::run_tool("coverage-infer", {"--train-pixels", dir.file("list.txt")}, dir);
  EXPECT_EQ(bad.code, 2);  // --model-out missing
}

}  // namespace
