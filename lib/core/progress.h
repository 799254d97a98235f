// Progress reporting through a callback the library calls.
//
// Library code reports `done` out of `total` work units for a named stage;
// the reporter decides how to show it: nothing, a bar on a terminal (stderr),
// or one JSON object per line (`--progress=json`), e.g.
//   {"stage":"place","done":120,"total":500,"fraction":0.24}
// Reporting is thread safe and rate limited, so it may be called per item
// from parallel loops.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

namespace gf {

enum class ProgressMode { none, bar, json };

class Progress {
 public:
  Progress() = default;
  explicit Progress(ProgressMode mode) : mode_(mode) {}
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();

  // Starts a stage of `total` units (replaces the previous stage).
  void begin(const std::string& stage, std::uint64_t total);
  // Adds `n` finished units to the current stage.
  void advance(std::uint64_t n = 1);
  // Marks the current stage complete.
  void finish();

  ProgressMode mode() const { return mode_; }

 private:
  void emit(std::uint64_t done, bool final);

  ProgressMode mode_ = ProgressMode::none;
  std::string stage_;
  std::uint64_t total_ = 0;
  std::atomic<std::uint64_t> done_{0};
  std::atomic<std::int64_t> last_emit_ms_{-1};
  std::mutex emit_mutex_;
  bool open_ = false;
};

// Picks the mode for `--progress` (auto | none | bar | json): auto shows a bar
// when stderr is a terminal and nothing otherwise.
ProgressMode parse_progress_mode(const std::string& text, bool quiet);

}  // namespace gf
