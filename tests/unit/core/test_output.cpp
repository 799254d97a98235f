// core/output.h: what a failed, refused or interrupted write leaves behind,
// and the input and output checks done before any work.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/output.h"

namespace {

namespace fs = std::filesystem;

struct Scratch {
  fs::path dir;
  Scratch() {
    char tmpl[] = "/tmp/gf-output-XXXXXX";
    dir = mkdtemp(tmpl);
  }
  ~Scratch() { fs::remove_all(dir); }
  std::string file(const std::string& name) const { return (dir / name).string(); }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void spit(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const gf::Error& e) {
    return e.where() + ": " + e.what();
  }
  return "";
}

TEST(Output, SetIsWrittenWholeAndLeavesNoTemporary) {
  Scratch s;
  gf::OutputSet set;
  set.add(s.file("a.txt"), "alpha");
  set.add(s.file("b.json"), "{}");
  set.commit();
  EXPECT_EQ(slurp(s.file("a.txt")), "alpha");
  EXPECT_EQ(slurp(s.file("b.json")), "{}");
  EXPECT_EQ(s.names(), (std::vector<std::string>{"a.txt", "b.json"}));
}

TEST(Output, AFailingSecondFileKeepsTheFirstAsItWas) {
  Scratch s;
  spit(s.file("a.txt"), "old");
  fs::create_directory(s.file("folder"));
  gf::OutputSet set;
  set.add(s.file("a.txt"), "new");
  set.add(s.file("folder"), "x");
  EXPECT_NE(error_of([&] { set.commit(); }).find("is a folder"), std::string::npos);
  EXPECT_EQ(slurp(s.file("a.txt")), "old");
  EXPECT_EQ(s.names(), (std::vector<std::string>{"a.txt", "folder"}));
}

TEST(Output, StreamedFilesAreWrittenInPiecesAndAFailingProducerLeavesNothing) {
  Scratch s;
  std::string expected;
  for (int i = 0; i < 3000; ++i) expected += "piece " + std::to_string(i) + "\n";
  gf::OutputSet set;
  int calls = 0;
  set.add_streamed(s.file("big.txt"), [&](const gf::OutputSet::Write& write) {
    ++calls;
    for (int i = 0; i < 3000; ++i) write("piece " + std::to_string(i) + "\n");
  });
  set.add(s.file("small.txt"), "x");
  set.commit();
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(slurp(s.file("big.txt")), expected);
  EXPECT_EQ(s.names(), (std::vector<std::string>{"big.txt", "small.txt"}));
  // A producer that fails halfway: the old files stay, no temporary is left,
  // and its error comes out.
  gf::OutputSet failing;
  failing.add(s.file("small.txt"), "new");
  failing.add_streamed(s.file("big.txt"), [&](const gf::OutputSet::Write& write) {
    write("half");
    throw gf::InputError("producer", "gave up");
  });
  EXPECT_EQ(error_of([&] { failing.commit(); }), "producer: gave up");
  EXPECT_EQ(slurp(s.file("big.txt")), expected);
  EXPECT_EQ(slurp(s.file("small.txt")), "x");
  EXPECT_EQ(s.names(), (std::vector<std::string>{"big.txt", "small.txt"}));
  // Streamed into a full device: a write error naming it.
  struct stat st {};
  if (stat("/dev/full", &st) != 0 || !S_ISCHR(st.st_mode)) GTEST_SKIP() << "no /dev/full here";
  gf::OutputSet full;
  full.add_streamed("/dev/full", [&](const gf::OutputSet::Write& write) { write(expected); });
  EXPECT_NE(error_of([&] { full.commit(); }).find("/dev/full: cannot write"), std::string::npos);
}

TEST(Output, AFullDeviceIsAnErrorAndStaysADevice) {
  struct stat st {};
  if (stat("/dev/full", &st) != 0 || !S_ISCHR(st.st_mode)) GTEST_SKIP() << "no /dev/full here";
  gf::OutputSet set;
  set.add("/dev/full", std::string(1 << 16, 'x'));
  try {
    set.commit();
    FAIL() << "writing to /dev/full succeeded";
  } catch (const gf::WriteError& e) {
    EXPECT_EQ(e.where(), "/dev/full");
    EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
  }
  ASSERT_EQ(stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/full was replaced by a file";
}

TEST(Output, DevicesFifosAndLinksAreWrittenThrough) {
  Scratch s;
  gf::OutputSet to_null;
  to_null.add("/dev/null", "nothing");
  to_null.commit();
  struct stat st {};
  ASSERT_EQ(stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));

  // A link: its target is replaced, the link stays a link.
  spit(s.file("target.txt"), "old");
  fs::create_symlink("target.txt", s.file("link.txt"));
  gf::OutputSet via_link;
  via_link.add(s.file("link.txt"), "new");
  via_link.commit();
  EXPECT_TRUE(fs::is_symlink(s.file("link.txt")));
  EXPECT_EQ(slurp(s.file("target.txt")), "new");

  // A FIFO: without a reader an error, not a wait; with one, the bytes arrive.
  ASSERT_EQ(mkfifo(s.file("pipe").c_str(), 0600), 0);
  gf::OutputSet no_reader;
  no_reader.add(s.file("pipe"), "x");
  EXPECT_NE(error_of([&] { no_reader.commit(); }).find("nobody reads"), std::string::npos);
  const int reader = open(s.file("pipe").c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  gf::OutputSet with_reader;
  with_reader.add(s.file("pipe"), "through");
  with_reader.commit();
  char buf[16] = {};
  EXPECT_EQ(read(reader, buf, sizeof buf), 7);
  close(reader);
  EXPECT_EQ(std::string(buf), "through");
  ASSERT_EQ(lstat(s.file("pipe").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

TEST(Output, LongLegalNamesFitTheirTemporary) {
  Scratch s;
  const std::string name(250, 'n');
  gf::OutputSet set;
  set.add(s.file(name), "long");
  set.commit();
  EXPECT_EQ(slurp(s.file(name)), "long");
  EXPECT_EQ(s.names().size(), 1u);
}

TEST(Output, TemporariesOfKilledRunsAreRemovedAndTheManifestComesLast) {
  Scratch s;
  // A run killed after writing its temporaries: PID 999999999 cannot exist.
  spit(s.file(".set.lod.json.gf-tmp-999999999"), "stale");
  spit(s.file(".set-lod0.glb.gf-tmp-999999999"), "stale");
  spit(s.file("set.lod.json"), "old manifest");
  gf::OutputSet set;
  set.add(s.file("set-lod0.glb"), "level");
  set.add(s.file("set.lod.json"), "manifest");
  set.commit();
  EXPECT_EQ(s.names(), (std::vector<std::string>{"set-lod0.glb", "set.lod.json"}));
  EXPECT_EQ(slurp(s.file("set.lod.json")), "manifest");
}

TEST(Output, ReplacedFilesKeepTheirModeAndTwoOutputsThroughALinkAreRefused) {
  Scratch s;
  spit(s.file("private.json"), "old");
  ASSERT_EQ(chmod(s.file("private.json").c_str(), 0600), 0);
  gf::OutputSet set;
  set.add(s.file("private.json"), "new");
  set.commit();
  struct stat st {};
  ASSERT_EQ(stat(s.file("private.json").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(slurp(s.file("private.json")), "new");

  // A dangling link names the file it would create: the same as naming that file.
  fs::create_symlink("x.json", s.file("a.json"));
  EXPECT_NE(error_of([&] {
              gf::check_paths({}, {{"-o", s.file("a.json")}, {"--preview", s.file("x.json")}});
            }).find("is also the output of -o"),
            std::string::npos);
  gf::OutputSet both;
  both.add(s.file("a.json"), "first");
  both.add(s.file("x.json"), "second");
  EXPECT_NE(error_of([&] { both.commit(); }).find("two outputs on one file"), std::string::npos);
  EXPECT_FALSE(fs::exists(s.file("x.json")));
  for (const std::string& name : s.names()) EXPECT_EQ(name.find(".gf-tmp-"), std::string::npos) << name;
}

TEST(Output, InputsMustBeRegularFiles) {
  Scratch s;
  EXPECT_NE(error_of([] { gf::read_file("/dev/zero"); }).find("not a regular file"), std::string::npos);
  EXPECT_NE(error_of([&] { gf::read_file(s.dir.string()); }).find("is a folder"), std::string::npos);
  EXPECT_NE(error_of([&] { gf::read_file(s.file("missing")); }).find("no such file"), std::string::npos);
  ASSERT_EQ(mkfifo(s.file("fifo").c_str(), 0600), 0);
  EXPECT_NE(error_of([&] { gf::read_file(s.file("fifo")); }).find("not a regular file"), std::string::npos);
  spit(s.file("big"), std::string(100, 'x'));
  EXPECT_NE(error_of([&] { gf::read_file(s.file("big"), 99); }).find("100 bytes, more than the limit of 99"),
            std::string::npos);
  EXPECT_EQ(gf::read_file(s.file("big"), 100).size(), 100u);
}

TEST(Output, PathsAreCheckedBeforeAnyWork) {
  Scratch s;
  spit(s.file("in.obj"), "v 0 0 0\n");
  fs::create_directory(s.file("sub"));
  fs::create_symlink("in.obj", s.file("alias.obj"));
  const std::vector<gf::PathUse> in = {{"-i", s.file("in.obj")}};
  // The input itself, through a link, through a relative detour.
  EXPECT_NE(error_of([&] {
              gf::check_paths(in, {{"-o", s.file("in.obj")}});
            }).find("is the input of -i"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              gf::check_paths(in, {{"-o", s.file("alias.obj")}});
            }).find("is the input of -i"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              gf::check_paths(in, {{"-o", s.file("sub/../in.obj")}});
            }).find("is the input of -i"),
            std::string::npos);
  // Two outputs on one new file; standard output twice.
  EXPECT_NE(error_of([&] {
              gf::check_paths(in, {{"-o", s.file("a.glb")}, {"--preview", s.file("sub/../a.glb")}});
            }).find("is also the output of -o"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              gf::check_paths(in, {{"-o", "-"}, {"--report", "-"}});
            }).find("already the output of -o"),
            std::string::npos);
  // A folder, a missing folder.
  EXPECT_NE(error_of([&] { gf::check_paths(in, {{"-o", s.file("sub")}}); }).find("is a folder"), std::string::npos);
  EXPECT_NE(error_of([&] {
              gf::check_paths(in, {{"-o", s.file("nowhere/x.json")}});
            }).find("does not exist"),
            std::string::npos);
  // Devices may be named twice; distinct files pass.
  EXPECT_EQ(error_of([&] { gf::check_paths(in, {{"-o", "/dev/null"}, {"--preview", "/dev/null"}}); }), "");
  EXPECT_EQ(error_of([&] { gf::check_paths(in, {{"-o", s.file("a.json")}, {"--preview", s.file("a.png")}}); }), "");
}

}  // namespace
