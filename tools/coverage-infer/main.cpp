// coverage-infer: vegetation coverage maps from RGB or RGB+NIR rasters
// without a learned model (vegetation index, automatic threshold,
// morphological clean-up). Writes the coverage raster (PNG + world file, or
// GeoTIFF), optionally the covered regions as GeoJSON polygons and a preview.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.h"
#include "core/output.h"
#include "core/tool.h"
#include "coverage/coverage_map.h"
#include "coverage/image_ops.h"
#include "coverage/pixel_classifier.h"
#include "coverage/raster.h"
#include "coverage/regions.h"
#include "geo/crs.h"
#include "ppm/merge_command.h"
#include "subcommands.h"

namespace {

namespace cov = gf::coverage;
using gf::io::Json;

struct Flags {
  std::string input, output, regions, preview, truth, truth_colour;
  std::string index = "auto", threshold = "auto", bands = "auto";
  std::string extent, crs;
  int open_radius = 1, close_radius = 1, min_area = 0, preview_size = 1600;
  double simplify = 0.5;
  bool pixel_units = false;
  bool cog = false;
  std::string model, train_pixels, model_out;  // learned models
  int model_tile = 0;
  std::uint64_t max_pixels = cov::kMaxRasterPixels;
};

std::vector<double> parse_numbers(const std::string& text, std::size_t count, const std::string& flag) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(part, &used));
      if (used != part.size() || !std::isfinite(v.back())) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw gf::UsageError(flag, "'" + text + "' is not a list of " + std::to_string(count) + " finite numbers");
    }
  }
  if (v.size() != count) throw gf::UsageError(flag, "expected " + std::to_string(count) + " comma-separated numbers");
  return v;
}

cov::BandLayout parse_bands(const std::string& s) {
  if (s == "rgb") return cov::BandLayout::rgb;
  if (s == "rgbn") return cov::BandLayout::rgbn;
  if (s == "rgba") return cov::BandLayout::rgba;
  return cov::BandLayout::automatic;
}

// The reference mask: a one-band raster (non-zero = covered) or an RGB(A)
// one where the pixels of `colour` are covered.
std::vector<std::uint8_t> read_truth(const std::string& path, const std::string& colour, int width, int height,
                                     std::uint64_t max_pixels) {
  const cov::Raster t = cov::read_raster(path, max_pixels);
  cov::refuse_no_data(t, "a reference mask");
  if (t.width != width || t.height != height)
    throw gf::InputError(path, "the reference is " + std::to_string(t.width) + "x" + std::to_string(t.height) +
                                   ", the image " + std::to_string(width) + "x" + std::to_string(height));
  std::vector<std::uint8_t> m(static_cast<std::size_t>(width) * height);
  if (colour.empty()) {
    if (t.channels != 1)
      throw gf::UsageError("--truth", path + " has " + std::to_string(t.channels) +
                                          " bands: give --truth-colour R,G,B for the covered class");
    for (std::size_t i = 0; i < m.size(); ++i) m[i] = t.data[i] > 0.0f;
    return m;
  }
  const auto c = parse_numbers(colour, 3, "--truth-colour");
  if (t.channels < 3) throw gf::UsageError("--truth-colour", path + " is not an RGB image");
  for (std::size_t i = 0; i < m.size(); ++i) {
    const float* p = &t.data[i * t.channels];
    m[i] = std::lround(p[0] * 255) == c[0] && std::lround(p[1] * 255) == c[1] && std::lround(p[2] * 255) == c[2];
  }
  return m;
}

std::vector<std::uint8_t> rgb_bytes(const cov::Raster& r) {
  const std::size_t n = static_cast<std::size_t>(r.width) * r.height;
  std::vector<std::uint8_t> rgb(n * 3);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      rgb[3 * i + c] = static_cast<std::uint8_t>(std::lround(std::clamp(r.data[i * r.channels + c], 0.0f, 1.0f) * 255));
  return rgb;
}

double round6(double v) { return gf::io::round_to(v, 6); }

// --train-pixels LIST --model-out FILE: trains the pixel model from --seed.
void train_pixel_model(const Flags& f, gf::CommonOptions& common) {
  if (f.model_out.empty()) throw gf::UsageError("--train-pixels", "needs --model-out FILE");
  const auto images = cov::read_training_list(f.train_pixels, f.max_pixels);
  common.info("training on " + std::to_string(images.size()) + " images, seed " + std::to_string(common.seed));
  const cov::CoverageModel model = cov::train_pixel_classifier(images, {}, common.seed);
  model.save(f.model_out);
  common.info("wrote " + f.model_out + " (" + model.description() + ")");
}

}  // namespace

int main(int argc, char** argv) {
  Flags f;
  coverage_infer::StatsFlags stats_flags;
  coverage_infer::TrainFlags train_flags;
  coverage_infer::FitFlags fit_flags;
  CLI::App* stats_command = nullptr;
  CLI::App* train_command = nullptr;
  CLI::App* fit_command = nullptr;
  CLI::App* reconstruct_command = nullptr;
  CLI::App* merge_command = nullptr;
  gf::ppm::MergeFlags merge_flags;
  return gf::run_tool(
      "coverage-infer",
      "Maps vegetation coverage in an RGB or RGB+NIR raster (GeoTIFF, PNG or JPEG with a world file).\n"
      "Built-in method: a vegetation index (NDVI with a NIR band, else ExG), an automatic threshold,\n"
      "then opening/closing; or a learned model (--model). Writes one 8-bit band: 0 = no vegetation, 255 = vegetation.",
      argc, argv,
      [&](CLI::App& app, gf::CommonOptions&) {
        stats_command = coverage_infer::add_stats_subcommand(app, stats_flags);
        train_command = coverage_infer::add_train_subcommand(app, train_flags);
        fit_command = coverage_infer::add_fit_subcommand(app, fit_flags);
        reconstruct_command = coverage_infer::add_reconstruct_subcommand(app, fit_flags);
        merge_command = gf::ppm::add_merge_subcommand(app, merge_flags, "lots", "coverage-infer fit --shard K/N");
        const std::string io = "Input and output";
        app.add_option("-i,--input", f.input, "Raster to map (RGB, or RGB+NIR as 4 bands)")
            ->check(gf::InputPath)
            ->group(io);
        app.add_option("-o,--output", f.output,
                       "Coverage raster: .png (+ world file when georeferenced, + .prj when the CRS is known), "
                       ".tif/.tiff (GeoTIFF, DEFLATE, with the georeference and any CRS), '-' = PNG on stdout")
            ->check(gf::OutputPath)
            ->group(io);
        app.add_flag("--cog", f.cog,
                     "Write the .tif/.tiff as a Cloud-Optimized GeoTIFF (tiles of 512 pixels, overviews of larger "
                     "maps)")
            ->group(io);
        app.add_option("--regions", f.regions, "Also write the covered regions as GeoJSON polygons (with holes)")
            ->check(gf::OutputPath)
            ->group(io);
        app.add_option("--preview", f.preview, "Also write a PNG: the image, coverage tinted, region outlines")
            ->check(gf::OutputPath)
            ->group(io);
        app.add_option("--preview-size", f.preview_size, "Longer side of the preview, pixels")
            ->check(CLI::Range(64, 8192))
            ->group(io);
        app.add_option("--max-pixels", f.max_pixels,
                       "Refuse rasters (and training lists) of more pixels than this, checked before decoding")
            ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 40))
            ->group(io);
        app.add_option("--bands", f.bands,
                       "Band layout: auto (3 = rgb, 4 = rgbn), rgb, rgbn (4th = NIR), rgba (4th = alpha)")
            ->check(CLI::IsMember({"auto", "rgb", "rgbn", "rgba"}))
            ->group(io);
        const std::string geo = "Georeference";
        app.add_option("--extent", f.extent, "minx,miny,maxx,maxy of the image in world units (replaces the file's)")
            ->group(geo);
        app.add_option("--crs", f.crs, "CRS of the georeference, e.g. EPSG:26911 or WKT (replaces the file's)")
            ->group(geo);
        app.add_flag("--pixel-units", f.pixel_units,
                     "Allow --regions without a georeference: coordinates in pixels (x right, y up)")
            ->group(geo);
        const std::string m = "Method";
        app.add_option("--index", f.index, "Vegetation index: auto (ndvi with NIR, else exg), exg, vari, gli, ndvi")
            ->check(CLI::IsMember({"auto", "exg", "vari", "gli", "ndvi"}))
            ->group(m);
        app.add_option(
               "--threshold", f.threshold,
               "auto (Otsu clamped to the index's plausible range, with a brightness gate on RGB), otsu (plain), "
               "or a fixed index value")
            ->group(m);
        app.add_option("--open", f.open_radius, "Opening radius, pixels: removes specks (0 = off)")
            ->check(CLI::Range(0, 100))
            ->group(m);
        app.add_option("--close", f.close_radius, "Closing radius, pixels: fills pin holes (0 = off)")
            ->check(CLI::Range(0, 100))
            ->group(m);
        app.add_option("--min-area", f.min_area, "Remove regions and holes smaller than this many pixels (0 = off)")
            ->check(CLI::Range(0, 100000000))
            ->group(m);
        app.add_option("--simplify", f.simplify,
                       "Region outline simplification tolerance, pixels (0 = exact pixel edges)")
            ->check(CLI::Range(0.0, 100.0))
            ->group(m);
        const std::string lm = "Learned model (instead of the index; --open/--close/--min-area still apply)";
        app.add_option(
               "--model", f.model,
               "FILE.onnx: network run by OpenCV dnn, input 1x3xHxW float RGB in [0,1] (native size, or tiles of "
               "--model-tile), output 1x1xHxW probability or 1xCxHxW scores (channel 1 = vegetation, softmax); "
               "vegetation where > 0.5. Any other file: a pixel model from --train-pixels, e.g. "
               "configs/coverage-pixel-dubai.yml.gz (satellite vegetation) or coverage-pixel-zurich.yml.gz (trees)")
            ->check(gf::InputPath)
            ->group(lm);
        app.add_option("--model-tile", f.model_tile, "ONNX: run in tiles of this many pixels (0 = whole image)")
            ->check(CLI::Range(0, 16384))
            ->group(lm);
        app.add_option(
               "--train-pixels", f.train_pixels,
               "Train a pixel model instead of mapping: LIST has lines 'IMAGE MASK [R,G,B] [WEIGHT]' (paths "
               "relative to LIST; R,G,B = vegetation colour of an RGB mask, else non-zero = vegetation); uses --seed")
            ->check(gf::InputPath)
            ->group(lm);
        app.add_option("--model-out", f.model_out, "Where --train-pixels writes the model (.yml.gz)")
            ->check(gf::OutputPath)
            ->group(lm);
        const std::string ev = "Evaluation";
        app.add_option("--truth", f.truth,
                       "Reference mask of the same size: print IoU and fraction error as JSON on stdout")
            ->check(gf::InputPath)
            ->group(ev);
        app.add_option("--truth-colour", f.truth_colour,
                       "R,G,B of the covered class in an RGB reference (default: a 1-band mask, non-zero = covered)")
            ->group(ev);
      },
      [&](gf::CommonOptions& common) {
        if (stats_command->parsed()) return coverage_infer::run_stats(stats_flags, common);
        if (train_command->parsed()) return coverage_infer::run_train(train_flags, common);
        fit_flags.max_pixels = f.max_pixels;
        if (fit_command->parsed()) return coverage_infer::run_fit(fit_flags, common);
        if (reconstruct_command->parsed()) return coverage_infer::run_reconstruct(fit_flags, common);
        if (merge_command->parsed()) return gf::ppm::run_merge(merge_flags, common, "coverage-infer", "lots");
        if (!f.train_pixels.empty()) return train_pixel_model(f, common);
        if (f.input.empty() || f.output.empty())
          throw gf::UsageError("", "give -i IMAGE -o COVERAGE.png, or a subcommand: stats, fit, reconstruct, train");
        if (!f.truth_colour.empty() && f.truth.empty()) throw gf::UsageError("--truth-colour", "needs --truth");
        if (f.output == "-" && !f.truth.empty())
          throw gf::UsageError("--truth", "prints to stdout, so -o cannot be '-' as well");
        if (f.output == "-") common.quiet = true;
        cov::CoverageOptions options;
        options.bands = parse_bands(f.bands);
        options.index = cov::parse_index(f.index, "--index");
        options.open_radius = f.open_radius;
        options.close_radius = f.close_radius;
        options.min_region_area = f.min_area;
        if (f.threshold == "auto") {
          options.threshold_mode = cov::CoverageOptions::Threshold::guarded;
        } else if (f.threshold == "otsu") {
          options.threshold_mode = cov::CoverageOptions::Threshold::otsu;
        } else {
          options.threshold_mode = cov::CoverageOptions::Threshold::fixed;
          options.threshold = parse_numbers(f.threshold, 1, "--threshold")[0];
        }
        // Check the output format before any work.
        const std::string ext = [&] {
          std::string e = f.output.substr(std::min(f.output.size(), f.output.find_last_of('.')));
          for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
          return e;
        }();
        if (f.output != "-" && ext != ".png" && ext != ".tif" && ext != ".tiff")
          throw gf::UsageError("-o", "the coverage raster must be .png, .tif or .tiff");
        if (f.cog && ext != ".tif" && ext != ".tiff")
          throw gf::UsageError("--cog", "a Cloud-Optimized GeoTIFF needs -o FILE.tif or FILE.tiff");
        if (!f.crs.empty()) {
          try {
            gf::geo::Crs::parse(f.crs, "--crs");
          } catch (const gf::InputError& e) {
            throw gf::UsageError("--crs", e.what());
          }
        }

        const cov::CoverageModel model = f.model.empty() ? cov::CoverageModel() : cov::CoverageModel::load(f.model);
        const auto extent = f.extent.empty() ? std::vector<double>() : parse_numbers(f.extent, 4, "--extent");
        if (!extent.empty() && !(extent[0] < extent[2] && extent[1] < extent[3]))
          throw gf::UsageError("--extent", "expected minx,miny,maxx,maxy with minx < maxx and miny < maxy");
        // The world file and .prj beside a PNG are outputs too.
        if (f.output != "-" && ext == ".png")
          gf::check_paths(
              {{"-i", f.input}, {"--truth", f.truth}, {"--model", f.model}},
              {{"-o (world file)", cov::world_file_path(f.output)}, {"-o (.prj)", cov::prj_path(f.output)}});
        cov::Raster raster = cov::read_raster(f.input, f.max_pixels);
        if (!extent.empty()) {
          const std::string crs = raster.georef.crs;
          try {
            raster.georef =
                cov::georeference_from_extent(extent[0], extent[1], extent[2], extent[3], raster.width, raster.height);
          } catch (const gf::InputError& e) {
            throw gf::UsageError("--extent", e.what());
          }
          raster.georef.crs = crs;
        }
        if (!f.crs.empty()) {
          if (!raster.georef.valid)
            throw gf::InputError(f.input, "has no georeference for --crs: give --extent or a world file");
          raster.georef.crs = f.crs;
        }
        if (!f.regions.empty() && !raster.georef.valid && !f.pixel_units)
          throw gf::InputError(
              f.input,
              "has no georeference (no GeoTIFF tags, no world file): give --extent minx,miny,maxx,maxy, "
              "or --pixel-units for regions in pixel coordinates");
        const auto& g = raster.georef;
        // A CRS given as WKT or PROJJSON is named by its name.
        const std::string crs_name =
            g.crs.find_first_of("[{") == std::string::npos ? g.crs : gf::geo::Crs::parse(g.crs, f.input).name();
        common.info(std::to_string(raster.width) + "x" + std::to_string(raster.height) + ", " +
                    std::to_string(raster.channels) + " bands, " +
                    (g.valid ? "georeferenced" + (g.crs.empty() ? std::string(" (CRS unknown)") : " in " + crs_name)
                             : std::string("not georeferenced")));

        gf::Progress progress(common.progress_mode());
        progress.begin("coverage", 1);
        const cov::CoverageResult result =
            f.model.empty() ? cov::coverage_map(raster, options)
                            : cov::classify(model, raster,
                                            {options.bands, f.open_radius, f.close_radius, f.min_area, f.model_tile});
        progress.finish();
        const std::string method = f.model.empty() ? cov::index_name(result.index_used) : "model";
        common.info((f.model.empty() ? "index " + method : model.description()) + ", threshold " +
                    std::to_string(result.threshold) + (result.automatic_threshold ? " (automatic)" : "") +
                    ", vegetation " + std::to_string(100.0 * result.vegetation_fraction) + " %");

        gf::OutputSet outputs;
        cov::GeoTiffOptions tiff;
        tiff.cog = f.cog;
        outputs.add(f.output, cov::encode_coverage(result.mask, result.width, result.height, g, f.output, tiff));
        if (g.valid && f.output != "-" && ext == ".png") {
          outputs.add(cov::world_file_path(f.output), cov::world_file_text(g));
          if (const std::string prj = cov::prj_text(g.crs); !prj.empty())
            outputs.add(cov::prj_path(f.output), prj + "\n");
        }
        if (!f.regions.empty()) {
          cov::RegionOptions ro;
          ro.simplify_px = f.simplify;
          const cov::RegionSet regions = cov::mask_regions(result.mask, result.width, result.height, g, ro);
          if (regions.dropped > 0)
            common.warn(f.regions, std::to_string(regions.dropped) + " region(s) left out: invalid rings");
          const Json generator = {{"tool", "coverage-infer"},
                                  {"version", gf::version_string()},
                                  {"args", common.command_line},
                                  {"crs", g.valid ? (g.crs.empty() ? Json("unknown") : Json(g.crs)) : Json("pixels")},
                                  {"index", method},
                                  {"threshold", round6(result.threshold)},
                                  {"vegetation_fraction", round6(result.vegetation_fraction)}};
          outputs.add(f.regions, cov::regions_geojson(regions, g, generator));
          common.info(std::to_string(regions.regions.size()) + " regions");
        }
        if (!f.preview.empty()) {
          cov::PreviewStyle style;
          style.max_side = f.preview_size;
          outputs.add(f.preview,
                      cov::render_coverage_preview(rgb_bytes(raster), result.mask, raster.width, raster.height, style));
        }
        std::string report;
        if (!f.truth.empty()) {
          const auto truth = read_truth(f.truth, f.truth_colour, raster.width, raster.height, f.max_pixels);
          const cov::MaskScore s = cov::score_mask(result.mask, truth);
          const Json j = {{"iou", round6(s.iou)},
                          {"predicted_fraction", round6(s.predicted_fraction)},
                          {"truth_fraction", round6(s.truth_fraction)},
                          {"fraction_error", round6(s.fraction_error())},
                          {"index", method},
                          {"threshold", round6(result.threshold)}};
          report = j.dump() + "\n";
        }
        outputs.commit();
        if (!report.empty()) std::fputs(report.c_str(), stdout);
      },
      /*presets=*/false);
}
