#include "core/tool.h"

#include <cstdio>
#include <exception>
#include <new>

#include "core/error.h"

namespace gf {

const char* version_string() { return "0.1.0"; }

void CommonOptions::warn(const std::string& where, const std::string& what) const {
  if (quiet) return;
  std::fprintf(stderr, "%s: warning: %s%s%s\n", tool.c_str(), where.c_str(), where.empty() ? "" : ": ", what.c_str());
}

void CommonOptions::info(const std::string& what) const {
  if (verbose > 0 && !quiet) std::fprintf(stderr, "%s: %s\n", tool.c_str(), what.c_str());
}

int run_tool(const std::string& tool, const std::string& description, int argc, char** argv,
             const std::function<void(CLI::App&, CommonOptions&)>& add_flags,
             const std::function<void(CommonOptions&)>& work, bool presets) {
  CommonOptions common;
  common.tool = tool;
  for (int i = 1; i < argc; ++i) common.command_line += (i > 1 ? " " : "") + std::string(argv[i]);

  CLI::App app(description, tool);
  app.option_defaults()->always_capture_default();
  app.get_formatter()->column_width(34);
  app.set_version_flag("--version", std::string(tool) + " " + version_string());
  add_flags(app, common);
  const std::string g = "Common";
  if (presets) {
    app.add_option("--config", common.config, "JSON file that overrides the built-in presets")->group(g);
    app.add_option("--set", common.sets, "Override one setting, NAME=VALUE (repeatable)")->group(g);
  }
  app.add_option("--seed", common.seed, "Random seed; same input and seed give identical output")->group(g);
  app.add_flag("-q,--quiet", common.quiet, "Print nothing but errors")->group(g);
  app.add_flag("-v,--verbose", common.verbose, "Say more about what is done")->group(g);
  // A bare --progress gives its "default" string, which is json.
  app.add_option("--progress", common.progress,
                 "Progress report: auto (the default: a bar on a terminal), none, bar, json (= a bare --progress)")
      ->expected(0, 1)
      ->default_str("json")
      ->group(g);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {  // an informational flag (--help-params) has done its work
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool.c_str(), e.what());
    std::fprintf(stderr, "%s: run '%s --help' for the flags\n", tool.c_str(), tool.c_str());
    return static_cast<int>(ExitCode::usage);
  }
  if (common.progress.empty()) common.progress = "json";

  try {
    work(common);
  } catch (const Error& e) {
    std::fprintf(stderr, "%s: error: %s%s%s\n", tool.c_str(), e.where().c_str(), e.where().empty() ? "" : ": ",
                 e.what());
    return static_cast<int>(e.code());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: error: out of memory\n", tool.c_str());
    return static_cast<int>(ExitCode::bad_input);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool.c_str(), e.what());
    return static_cast<int>(ExitCode::bad_input);
  }
  return 0;
}

}  // namespace gf
