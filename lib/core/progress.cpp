#include "core/progress.h"

#include <unistd.h>
#include <chrono>
#include <cstdio>

#include "core/error.h"

namespace gf {

namespace {
std::int64_t now_ms() {
  using namespace std::chrono;
  return duration_cast<milliseconds>(steady_clock::now().time_since_epoch()).count();
}
}  // namespace

Progress::~Progress() {
  if (open_) finish();
}

void Progress::begin(const std::string& stage, std::uint64_t total) {
  if (open_) finish();
  stage_ = stage;
  total_ = total;
  done_ = 0;
  last_emit_ms_ = -1;
  open_ = true;
  emit(0, false);
}

void Progress::advance(std::uint64_t n) {
  if (mode_ == ProgressMode::none) return;
  const std::uint64_t done = done_.fetch_add(n) + n;
  const std::int64_t t = now_ms();
  std::int64_t last = last_emit_ms_.load();
  // At most ten updates a second.
  if (t - last < 100 || !last_emit_ms_.compare_exchange_strong(last, t)) return;
  emit(done, false);
}

void Progress::finish() {
  if (!open_) return;
  open_ = false;
  emit(total_, true);
}

void Progress::emit(std::uint64_t done, bool final) {
  if (mode_ == ProgressMode::none) return;
  std::lock_guard<std::mutex> lock(emit_mutex_);
  const double fraction = total_ ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  if (mode_ == ProgressMode::json) {
    std::fprintf(stderr, "{\"done\":%llu,\"fraction\":%.4f,\"stage\":\"%s\",\"total\":%llu}\n",
                 static_cast<unsigned long long>(done), fraction, stage_.c_str(),
                 static_cast<unsigned long long>(total_));
  } else {
    const int width = 30;
    const int filled = static_cast<int>(fraction * width + 0.5);
    std::fprintf(stderr, "\r%-12s [%.*s%*s] %5.1f%%", stage_.c_str(), filled, "##############################",
                 width - filled, "", 100.0 * fraction);
    if (final) std::fputc('\n', stderr);
  }
  std::fflush(stderr);
}

ProgressMode parse_progress_mode(const std::string& text, bool quiet) {
  if (text == "json") return ProgressMode::json;
  if (quiet || text == "none") return ProgressMode::none;
  if (text == "bar") return ProgressMode::bar;
  if (text == "auto" || text.empty()) return isatty(STDERR_FILENO) ? ProgressMode::bar : ProgressMode::none;
  throw UsageError("--progress", "unknown mode '" + text + "' (auto, none, bar, json)");
}

}  // namespace gf
