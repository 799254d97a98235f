// City-scale benchmark (run by scripts/bench; not a test): a synthetic city
// of `lots` lots (default 100,000: blocks of 4 x 4 lots of 30 x 40 m on a
// street grid with 12 m streets, a building on each lot, zones by block;
// deterministic) placed by ppm-place in N shards (default 16) one after the
// other, then merged. Reports each shard's time and peak memory, the merge's,
// the one-machine run's, and the projection to 860,000 lots (New York's tax
// lots) on 100 cores from the model t(shard) = a L + b L / N (every shard
// reads and plans all L lots; it places L / N).
//   city_bench [LOTS] [N]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Run {
  double seconds = 0.0;
  double peak_mib = 0.0;
  int status = -1;
};

// Runs argv[0] (a path) with `args`, stdout and stderr to /dev/null; wall
// time and the child's peak resident memory.
Run run(const std::vector<std::string>& args) {
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  Run r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.peak_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

void write_city(const std::string& path, int lots) {
  std::ofstream out(path);
  out << "{\"type\":\"FeatureCollection\",\"features\":[\n";
  const char* zones[] = {"residential", "residential", "commercial", "industrial", "other", "residential"};
  const int blocks_per_row = std::max(1, static_cast<int>(std::ceil(std::sqrt(lots / 16.0))));
  const double lot_w = 30, lot_h = 40, street = 12;
  const double block_w = 4 * lot_w + street, block_h = 4 * lot_h + street;
  bool first = true;
  char buf[600];
  for (int n = 0; n < lots; ++n) {
    const int block = n / 16, in_block = n % 16;
    const int bx = block % blocks_per_row, by = block / blocks_per_row;
    const double x = bx * block_w + (in_block % 4) * lot_w, y = by * block_h + (in_block / 4) * lot_h;
    const char* zone = zones[(bx * 7 + by * 3) % 6];
    std::snprintf(buf, sizeof buf,
                  "%s{\"type\":\"Feature\",\"properties\":{\"id\":\"lot-%d\",\"zone\":\"%s\"},\"geometry\":{\"type\":"
                  "\"Polygon\",\"coordinates\":[[[%g,%g],[%g,%g],[%g,%g],[%g,%g],[%g,%g]]]}}",
                  first ? "" : ",\n", n, zone, x, y, x + lot_w, y, x + lot_w, y + lot_h, x, y + lot_h, x, y);
    out << buf;
    first = false;
    // The building: 12 x 14 m set back 6 m from the street side.
    const double hx = x + 9, hy = y + 6;
    std::snprintf(buf, sizeof buf,
                  ",\n{\"type\":\"Feature\",\"properties\":{\"kind\":\"building\",\"height\":%d},\"geometry\":{"
                  "\"type\":\"Polygon\",\"coordinates\":[[[%g,%g],[%g,%g],[%g,%g],[%g,%g],[%g,%g]]]}}",
                  8 + n % 5 * 3, hx, hy, hx + 12, hy, hx + 12, hy + 14, hx, hy + 14, hx, hy);
    out << buf;
  }
  out << "\n]}\n";
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int lots = argc > 1 ? std::atoi(argv[1]) : 100000;
  const int n = argc > 2 ? std::atoi(argv[2]) : 16;
  const char* bin_env = std::getenv("GF_BIN_DIR");
  const std::string bin = bin_env ? bin_env : fs::path(argv[0]).parent_path().parent_path().string() + "/tools";
  const fs::path dir = fs::temp_directory_path() / ("gf-city-bench-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string city = (dir / "city.geojson").string();
  write_city(city, lots);
  std::printf("city          %d lots with a building each, %.0f MB of GeoJSON, %d shards one after the other\n", lots,
              static_cast<double>(fs::file_size(city)) / 1e6, n);
  const std::string place = bin + "/ppm-place";
  const std::vector<std::string> common = {place,    "-i", city, "--units",      "metres",
                                           "--seed", "3",  "-q", "--max-plants", "1e8"};

  std::vector<double> times, peaks;
  std::vector<std::string> merge = {place, "merge", "-q", "-o", (dir / "merged.geojson").string(), "-i"};
  for (int k = 0; k < n; ++k) {
    std::vector<std::string> args = common;
    const std::string out = (dir / ("shard-" + std::to_string(k) + ".geojson")).string();
    for (const std::string& a :
         {std::string("-o"), out, std::string("--shard"), std::to_string(k) + "/" + std::to_string(n)})
      args.push_back(a);
    const Run r = run(args);
    if (r.status != 0) {
      std::printf("  shard %d failed (exit %d)\n", k, r.status);
      return 1;
    }
    times.push_back(r.seconds);
    peaks.push_back(r.peak_mib);
    merge.push_back(out);
  }
  const Run m = run(merge);
  // One machine, to the merge's path (the generator records it).
  const fs::path merged = dir / "merged.geojson";
  fs::rename(merged, dir / "merged.shards.geojson");
  std::vector<std::string> whole = common;
  whole.push_back("-o");
  whole.push_back(merged.string());
  const Run one = run(whole);
  std::printf("  shard time          min %.2f  median %.2f  max %.2f s\n",
              *std::min_element(times.begin(), times.end()), median(times),
              *std::max_element(times.begin(), times.end()));
  std::printf("  shard peak memory   min %.0f  median %.0f  max %.0f MiB\n",
              *std::min_element(peaks.begin(), peaks.end()), median(peaks),
              *std::max_element(peaks.begin(), peaks.end()));
  std::printf("  merge               %.2f s, %.0f MiB%s\n", m.seconds, m.peak_mib, m.status ? " (FAILED)" : "");
  std::printf("  one machine         %.2f s, %.0f MiB\n", one.seconds, one.peak_mib);
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string a_bytes = bytes(merged), b_bytes = bytes(dir / "merged.shards.geojson");
  std::printf("  merged = one machine          %s (%.1f MB)\n",
              a_bytes == b_bytes ? "byte for byte" : "NO, THEY DIFFER", static_cast<double>(a_bytes.size()) / 1e6);
  // t(shard) = a L + b L / N, from the one-machine run (N = 1) and the median shard.
  const double l = lots;
  const double b = (one.seconds - median(times)) / (l * (1.0 - 1.0 / n));
  const double a = one.seconds / l - b;
  const double big = 860000.0, cores = 100.0;
  std::printf("  model               every shard: %.2f us a lot to read and plan, %.2f us a lot it places\n", a * 1e6,
              b * 1e6);
  std::printf("  860,000 lots, 100 shards on 100 cores: %.0f s a shard (%.0f s of it reading the whole city)\n",
              a * big + b * big / cores, a * big);
  fs::remove_all(dir);
  return 0;
}
