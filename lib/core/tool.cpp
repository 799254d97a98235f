#include "core/tool.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>

#include "core/error.h"
#include "core/output.h"

namespace gf {

const char* version_string() { return "0.1.0"; }

// Marker validators: they accept every value; run_tool finds them by name.
const CLI::Validator InputPath([](std::string&) { return std::string(); }, "", "gf-input");
const CLI::Validator OutputPath([](std::string&) { return std::string(); }, "", "gf-output");

std::string printable(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out;
}

namespace {

bool has_validator(CLI::Option* opt, const std::string& name) {
  try {
    return opt->get_validator(name) != nullptr;
  } catch (const CLI::OptionNotFound&) {
    return false;
  }
}

// The marked paths and the numeric values of `app` and of every subcommand
// that was given.
void collect(CLI::App& app, std::vector<PathUse>& inputs, std::vector<PathUse>& outputs) {
  for (CLI::Option* opt : app.get_options()) {
    if (opt->count() == 0) continue;
    const std::string flag = opt->get_name();
    const bool in = has_validator(opt, "gf-input"), out = has_validator(opt, "gf-output");
    const std::string type = opt->get_type_name();
    for (const std::string& value : opt->results()) {
      if (in) inputs.push_back({flag, value});
      if (out) outputs.push_back({flag, value});
      if (type.rfind("FLOAT", 0) == 0) {
        const double v = std::strtod(value.c_str(), nullptr);
        if (!std::isfinite(v)) throw UsageError(flag, "must be a finite number, got '" + printable(value) + "'");
      }
    }
  }
  for (CLI::App* sub : app.get_subcommands())
    if (sub->parsed()) collect(*sub, inputs, outputs);
}

// Integer flags in decimal only: CLI11 reads "0100" as octal and an unsigned
// "-1" as 2^64 - 1. Leading zeros are dropped; a sign on an unsigned flag,
// hexadecimal and anything else is refused (exit 2) before conversion.
void decimal_integers(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    const std::string type = opt->get_type_name();
    const bool is_unsigned = type.rfind("UINT", 0) == 0;
    if (!is_unsigned && type.rfind("INT", 0) != 0) continue;
    opt->transform(CLI::Validator(
        [is_unsigned](std::string& v) {
          const bool minus = !v.empty() && v[0] == '-' && !is_unsigned;
          const std::string digits = v.substr(minus ? 1 : 0);
          if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
            return std::string(is_unsigned ? "expected a whole number of 0 or more in decimal, got '"
                                           : "expected a whole number in decimal, got '") +
                   v + "'";
          const std::size_t first = std::min(digits.find_first_not_of('0'), digits.size() - 1);
          v = (minus ? "-" : "") + digits.substr(first);
          return std::string();
        },
        "", "gf-decimal"));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) decimal_integers(*sub);
}

void print_error(const std::string& tool, const std::string& where, const std::string& what) {
  std::fprintf(stderr, "%s: error: %s%s%s\n", tool.c_str(), printable(where).c_str(), where.empty() ? "" : ": ",
               printable(what).c_str());
}

}  // namespace

void CommonOptions::warn(const std::string& where, const std::string& what) const {
  if (quiet) return;
  std::fprintf(stderr, "%s: warning: %s%s%s\n", tool.c_str(), printable(where).c_str(), where.empty() ? "" : ": ",
               printable(what).c_str());
}

void CommonOptions::info(const std::string& what) const {
  if (verbose > 0 && !quiet) std::fprintf(stderr, "%s: %s\n", tool.c_str(), printable(what).c_str());
}

int run_tool(const std::string& tool, const std::string& description, int argc, char** argv,
             const std::function<void(CLI::App&, CommonOptions&)>& add_flags,
             const std::function<void(CommonOptions&)>& work, bool presets) {
  CommonOptions common;
  common.tool = tool;
  for (int i = 1; i < argc; ++i) common.command_line += (i > 1 ? " " : "") + std::string(argv[i]);
  common.arguments.assign(argv + std::min(argc, 1), argv + argc);

  CLI::App app(description, tool);
  app.option_defaults()->always_capture_default();
  app.get_formatter()->column_width(34);
  app.set_version_flag("--version", std::string(tool) + " " + version_string());
  add_flags(app, common);
  const std::string g = "Common";
  if (presets) {
    app.add_option("--config", common.config, "JSON file that overrides the built-in presets")
        ->check(InputPath)
        ->group(g);
    app.add_option("--set", common.sets, "Override one setting, NAME=VALUE (repeatable)")->group(g);
  }
  app.add_option("--seed", common.seed, "Random seed; same input and seed give identical output")
      ->check(CLI::Validator(
          [](std::string& v) {
            errno = 0;
            const bool digits = !v.empty() && v.size() <= 20 && v.find_first_not_of("0123456789") == std::string::npos;
            if (digits) std::strtoull(v.c_str(), nullptr, 10);
            return digits && errno != ERANGE ? std::string()
                                             : "expected a whole number from 0 to 2^64 - 1, got '" + v + "'";
          },
          "", "seed"))
      ->group(g);
  app.add_flag("-q,--quiet", common.quiet, "Print nothing but errors")->group(g);
  app.add_flag("-v,--verbose", common.verbose, "Say more about what is done")->group(g);
  // A bare --progress gives its "default" string, which is json.
  app.add_option("--progress", common.progress,
                 "Progress report: auto (the default: a bar on a terminal), none, bar, json (= a bare --progress)")
      ->expected(0, 1)
      ->default_str("json")
      ->group(g);

  decimal_integers(app);
  // A closed pipe is a write error (exit 3), not a death by SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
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
    print_error(tool, "", e.what());
    std::fprintf(stderr, "%s: run '%s --help' for the flags\n", tool.c_str(), tool.c_str());
    return static_cast<int>(ExitCode::usage);
  }
  if (common.progress.empty()) common.progress = "json";

  try {
    std::vector<PathUse> inputs, outputs;
    collect(app, inputs, outputs);
    check_paths(inputs, outputs);
    work(common);
    if (!flush_stdout()) throw WriteError("standard output", "cannot write (closed, full or a broken pipe)");
  } catch (const Error& e) {
    print_error(tool, e.where(), e.what());
    return static_cast<int>(e.code());
  } catch (const std::bad_alloc&) {
    print_error(tool, "", "out of memory");
    return static_cast<int>(ExitCode::bad_input);
  } catch (const std::exception& e) {
    print_error(tool, "", e.what());
    return static_cast<int>(ExitCode::bad_input);
  }
  return 0;
}

}  // namespace gf
