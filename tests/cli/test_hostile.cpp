// The hostile corpus (tests/data/hostile/*.json): malformed and crafted
// inputs, conflicting paths and unwritable outputs, each run through a tool
// with its expected exit code. For every case: no signal, no time-out, the
// expected code and message, nothing left in the output folder after a
// failure (and the expected outputs after a success), no temporary left
// anywhere, inputs unchanged, and (where strace exists) no attempt to open
// the file the case names as forbidden.
//
// A manifest is a JSON array of cases:
//   {"name": "...", "tool": "gestalt-group", "args": ["-i", "{hostile}/...", "-o", "{out}/g.json"],
//    "exit": 1, "stderr": "substring", "outputs": ["g.json"], "copy": [["{hostile}/a.obj", "{out}/a.obj"]],
//    "forbidden": "/etc/passwd"}
// with {hostile} = tests/data/hostile, {generated} = big files made here at
// run time, {data} = examples/data, {test_data} = tests/data, {out} = a
// fresh folder per case. "copy" puts inputs into {out} first (they must
// come out unchanged); "outputs" lists what a successful run leaves there.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "cli_util.h"

namespace {

using cli::Json;
namespace fs = std::filesystem;

const std::string kHostile = std::string(GF_TEST_DATA) + "/hostile";

// A folder of our own under the temporary folder, removed when the process
// ends. The removal lives in the destructor of the object that holds the
// path: a function registered with atexit while a function-local static is
// being built runs after that static is destroyed, and then reads a freed
// string (which once read as "/": never again). Nothing but a folder named
// as mkdtemp made it is ever removed.
class ScratchFolder {
 public:
  explicit ScratchFolder(const std::string& prefix) {
    std::string tmpl = (fs::temp_directory_path() / (prefix + "XXXXXX")).string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed for " + tmpl);
    path_ = tmpl;
    prefix_ = (fs::temp_directory_path() / prefix).string();
  }
  ~ScratchFolder() {
    // Only the folder mkdtemp made: below the temporary folder, named PREFIX + 6 characters.
    if (path_.size() == prefix_.size() + 6 && path_.compare(0, prefix_.size(), prefix_) == 0 &&
        path_.find('\0') == std::string::npos) {
      std::error_code ec;
      fs::remove_all(path_, ec);
    }
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_, prefix_;
};

// Big hostile files, written once per process into a temporary folder.
const std::string& generated() {
  static const ScratchFolder folder("gf-hostile-");
  static const std::string dir = [] {
    const std::string d = folder.path();
    const int n = 100000;
    auto nest = [](int levels, const std::string& open, const std::string& inner, const std::string& close) {
      std::string s;
      s.reserve(levels * (open.size() + close.size()) + inner.size());
      for (int i = 0; i < levels; ++i) s += open;
      s += inner;
      for (int i = 0; i < levels; ++i) s += close;
      return s;
    };
    const std::string lot =
        R"({"type": "Feature", "id": "a", "properties": {"zone": "residential", "deep": DEEP}, "geometry": {"type": "Polygon", "coordinates": [[[0,0],[40,0],[40,30],[0,30],[0,0]]]}})";
    std::string deep_property = lot;
    deep_property.replace(deep_property.find("DEEP"), 4, nest(n, "[", "", "]"));
    cli::write_text(d + "/deep-property.geojson",
                    R"({"type": "FeatureCollection", "features": [)" + deep_property + "]}");
    cli::write_text(d + "/deep-top.geojson",
                    nest(n, R"({"type": "FeatureCollection", "features": [], "x": )", "0", "}"));
    cli::write_text(d + "/deep-config.json", nest(n, R"({"defaults": )", "{}", "}"));
    cli::write_text(d + "/deep-groups.json", nest(n, "[", "", "]"));
    return d;
  }();
  return dir;
}

struct Case {
  std::string manifest;
  Json spec;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.manifest << ": " << c.spec.value("name", "?"); }

std::vector<Case> load_cases() {
  std::vector<Case> cases;
  std::vector<fs::path> manifests;
  for (const auto& e : fs::directory_iterator(kHostile))
    if (e.path().extension() == ".json") manifests.push_back(e.path());
  std::sort(manifests.begin(), manifests.end());
  for (const fs::path& m : manifests)
    for (const Json& c : cli::read_json(m.string())) cases.push_back({m.filename().string(), c});
  return cases;
}

std::string substitute(std::string s, const std::string& out) {
  const std::pair<std::string, std::string> keys[] = {{"{hostile}", kHostile},
                                                      {"{generated}", generated()},
                                                      {"{data}", std::string(GF_SOURCE_DIR) + "/examples/data"},
                                                      {"{test_data}", GF_TEST_DATA},
                                                      {"{out}", out}};
  for (const auto& [key, value] : keys)
    for (std::size_t p = s.find(key); p != std::string::npos; p = s.find(key, p + value.size()))
      s.replace(p, key.size(), value);
  return s;
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

bool have_strace() { return std::system("command -v strace >/dev/null 2>&1") == 0; }

// Every temporary output file under `dir` (OutputSet names them .NAME.gf-tmp-PID).
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->path().filename().string().find(".gf-tmp-") != std::string::npos) found.push_back(it->path().string());
  return found;
}

class Hostile : public ::testing::TestWithParam<Case> {};

TEST_P(Hostile, GivesItsExitCodeAndLeavesNothingBehind) {
  const Json& c = GetParam().spec;
  SCOPED_TRACE(GetParam().manifest + ": " + c.value("name", "?"));
  cli::TempDir scratch;
  const fs::path out = scratch.path() / "out";
  fs::create_directory(out);
  std::map<std::string, std::string> copies;  // path in {out} -> its bytes
  for (const Json& pair : c.value("copy", Json::array())) {
    const std::string from = substitute(pair[0], out.string()), to = substitute(pair[1], out.string());
    fs::copy_file(from, to);
    copies[fs::path(to).filename().string()] = cli::read_text(to);
  }
  const std::string log = scratch.file("strace.log"), err = scratch.file("stderr.txt");
  const bool trace = c.contains("forbidden") && have_strace();
  std::string cmd = "GF_CONFIG_DIR=" + quote(cli::config_dir()) + " timeout -k 5 120 ";
  if (trace) cmd += "strace -f -qq -e trace=open,openat,openat2 -o " + quote(log) + " ";
  cmd += quote(std::string(GF_BIN_DIR) + "/" + c.at("tool").get<std::string>());
  for (const Json& a : c.at("args")) cmd += " " + quote(substitute(a, out.string()));
  cmd += " </dev/null >" + quote(scratch.file("stdout.txt")) + " 2>" + quote(err);
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << cmd;
  const int code = WEXITSTATUS(status);
  const std::string stderr_text = cli::read_text(err);
  ASSERT_NE(code, 124) << "timed out: " << cmd;
  ASSERT_LT(code, 128) << "killed by signal " << code - 128 << ": " << cmd << "\n" << stderr_text;
  EXPECT_EQ(code, c.at("exit").get<int>()) << cmd << "\n" << stderr_text;
  if (c.contains("stderr")) {
    EXPECT_NE(stderr_text.find(c["stderr"].get<std::string>()), std::string::npos) << stderr_text;
  }
  if (code != 0) {
    EXPECT_NE(stderr_text.find(": error: "), std::string::npos) << "a failure must say why: " << stderr_text;
  }

  std::set<std::string> expected;
  for (const auto& [name, bytes] : copies) expected.insert(name);
  if (code == 0)
    for (const Json& o : c.value("outputs", Json::array())) expected.insert(substitute(o, out.string()));
  std::set<std::string> present;
  for (const auto& e : fs::directory_iterator(out)) present.insert(e.path().filename().string());
  EXPECT_EQ(present, expected) << "the output folder after exit " << code;
  for (const auto& [name, bytes] : copies)
    EXPECT_EQ(cli::read_text((out / name).string()), bytes) << name << " changed";
  EXPECT_EQ(temporaries(scratch.path()), std::vector<std::string>{});
  EXPECT_EQ(temporaries(kHostile), std::vector<std::string>{});
  if (trace) {
    const std::string opened = cli::read_text(log);
    const std::string forbidden = substitute(c["forbidden"], out.string());
    EXPECT_EQ(opened.find(forbidden), std::string::npos) << "tried to open " << forbidden;
  }
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string n = fs::path(info.param.manifest).stem().string() + "_" + info.param.spec.value("name", "case");
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Corpus, Hostile, ::testing::ValuesIn(load_cases()), case_name);

// Standard output that is closed or full is an error, not a success.
TEST(HostileOutput, ClosedOrFullStandardOutputIsExitThree) {
  cli::TempDir scratch;
  const std::string tool = quote(std::string(GF_BIN_DIR) + "/ppm-place");
  const std::string lots = quote(std::string(GF_SOURCE_DIR) + "/examples/data/lots-metres.geojson");
  const std::string env = "GF_CONFIG_DIR=" + quote(cli::config_dir()) + " ";
  for (const std::string& redirect : {std::string(">&-"), std::string(">/dev/full")}) {
    const std::string cmd =
        env + tool + " -i " + lots + " --units metres -o - " + redirect + " 2>" + quote(scratch.file("err"));
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << cmd;
    EXPECT_EQ(WEXITSTATUS(status), 3) << cmd << "\n" << cli::read_text(scratch.file("err"));
    EXPECT_NE(cli::read_text(scratch.file("err")).find("standard output"), std::string::npos);
  }
  struct stat st {};
  ASSERT_EQ(stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/full was replaced by a file";
}

// Each tool on its largest bundled input under a 2 GiB address-space limit
// (ulimit -v): a success, or exit 1 with a message, never a signal.
// GCC says __SANITIZE_ADDRESS__, clang __has_feature(address_sanitizer).
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GF_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define GF_TEST_ASAN 1
#endif

TEST(HostileOutput, EveryToolWithinTwoGigabytesOfAddressSpace) {
#if defined(GF_TEST_ASAN)
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit";
#endif
  cli::TempDir scratch;
  const std::string bin = std::string(GF_BIN_DIR) + "/", data = std::string(GF_SOURCE_DIR) + "/examples/data/";
  const std::string berlin = data + "berlin-neukoelln/", model = data + "ingolstadt-4018257/4018257.obj";
  auto out = [&](const std::string& name) { return quote(scratch.file(name)); };
  const std::vector<std::string> commands = {
      "ppm-place --osm-highways " + quote(berlin + "highways.geojson") + " --osm-areas " +
          quote(berlin + "areas.geojson") + " --osm-buildings " + quote(berlin + "buildings.geojson") + " -o " +
          out("plants.geojson") + " --lots-output " + out("lots.geojson") + " --preview " + out("plants.png"),
      "coverage-infer stats -i " + quote(berlin + "trees.geojson") + " --lots " + out("lots.geojson") + " --compare " +
          out("plants.geojson") + " --uniform --by-zone -o " + out("stats.json") + " --plot " + out("stats.png"),
      "coverage-infer fit -i " + quote(berlin + "trees.geojson") + " --lots " + out("lots.geojson") + " -o " +
          out("fitted.geojson"),
      "grow-trees -i " + out("plants.geojson") + " --lots " + out("lots.geojson") + " --only block-0 -o " +
          out("trees.glb") + " --preview " + out("trees.png"),
      "gestalt-group -i " + quote(model) + " -o " + out("groups.json") + " --preview " + out("groups.png"),
      "abstract -i " + quote(model) + " -g " + out("groups.json") + " -o " + out("abstract.glb") + " --preview " +
          out("abstract.png"),
      "lod-chain -i " + quote(model) + " -g " + out("groups.json") + " -o " + out("set") + " --levels 2 --views 8"};
  for (const std::string& c : commands) {
    const std::string cmd = "ulimit -v 2097152; GF_CONFIG_DIR=" + quote(cli::config_dir()) + " " + quote(bin) + c +
                            " >/dev/null 2>" + out("err");
    const int status = std::system(("bash -c " + quote(cmd)).c_str());
    ASSERT_TRUE(WIFEXITED(status)) << c;
    const int code = WEXITSTATUS(status);
    EXPECT_TRUE(code == 0 || (code == 1 && cli::read_text(scratch.file("err")).find("error:") != std::string::npos))
        << c << ": exit " << code << "\n"
        << cli::read_text(scratch.file("err"));
  }
}

}  // namespace

namespace {

// A set whose manifest readers trust (lod-chain: PREFIX-lodK.glb, then
// PREFIX.lod.json) killed with SIGKILL while it writes and renames the set: whenever a manifest is there, every level
// it names is there with the bytes it records; the next run leaves no temporary behind.
std::string set_problem(const cli::TempDir& t) {
  const std::string manifest = t.file("set.lod.json");
  if (!std::filesystem::exists(manifest)) return "";
  const Json m = cli::read_json(manifest);
  for (const Json& level : m.at("levels")) {
    const std::string file = t.file(level.at("file").get<std::string>());
    if (!std::filesystem::exists(file)) return "the manifest names " + file + ", which is not there";
    if (std::filesystem::file_size(file) != level.at("bytes").get<std::uintmax_t>())
      return file + " is not the file the manifest describes (a mixed set)";
  }
  return "";
}

TEST(HostileOutput, ASetKilledAtAnyMomentStaysConsistent) {
  cli::TempDir t;
  const std::string model = std::string(GF_SOURCE_DIR) + "/examples/data/ingolstadt-4018257/4018257.obj";
  auto args = [&](int levels) {
    return std::vector<std::string>{"-i", model,     "-o", t.file("set"), "--levels", std::to_string(levels),
                                    "-q", "--views", "2",  "--samples",   "500"};
  };
  ASSERT_EQ(cli::run_tool("lod-chain", args(3), t).code, 0);
  ASSERT_TRUE(set_problem(t).empty()) << set_problem(t);
  const std::string tool = std::string(GF_BIN_DIR) + "/lod-chain";
  int killed = 0;
  for (int i = 0; i < 6; ++i) {
    // Runs of 2 and 3 levels in turn, killed i milliseconds after their
    // first temporary appears: in the middle of writing and renaming the
    // set, whatever the machine's load.
    std::string cmd = "GF_CONFIG_DIR='" + cli::config_dir() + "' '" + tool + "'";
    for (const std::string& a : args(2 + i % 2)) cmd += " '" + a + "'";
    const std::string script = cmd + " & p=$!; while kill -0 $p 2>/dev/null; do set -- '" + t.path().string() +
                               "'/.*gf-tmp*; [ -e \"$1\" ] && break; sleep 0.001; done; sleep 0.00" +
                               std::to_string(i) + "; kill -9 $p 2>/dev/null && echo killed; wait $p";
    const cli::RunResult r = cli::run_program("sh", {"-c", script}, t);
    if (r.out.find("killed") != std::string::npos) ++killed;
    const std::string problem = set_problem(t);
    EXPECT_TRUE(problem.empty()) << "killed " << i << " ms into its commit: " << problem;
  }
  EXPECT_GE(killed, 1) << "every run had finished before its kill: nothing was tested";
  ASSERT_EQ(cli::run_tool("lod-chain", args(3), t).code, 0);
  EXPECT_TRUE(set_problem(t).empty()) << set_problem(t);
  for (const std::string& name : t.entries())
    EXPECT_EQ(name.find(".gf-tmp"), std::string::npos) << "a temporary left behind: " << name;
}

}  // namespace
