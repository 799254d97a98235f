// Typed errors of the library. Library code throws; only a tool's main
// catches (core/tool.h) and maps the type to the exit code:
//   0 success, 1 bad input data, 2 usage, 3 cannot write.
#pragma once

#include <stdexcept>
#include <string>

namespace gf {

enum class ExitCode : int { ok = 0, bad_input = 1, usage = 2, cannot_write = 3 };

// Base class: `where` names the file (and feature or line) the problem is in,
// `what()` says what is wrong. Messages print as "tool: error: where: what".
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, std::string where, const std::string& what)
      : std::runtime_error(what), code_(code), where_(std::move(where)) {}
  ExitCode code() const { return code_; }
  const std::string& where() const { return where_; }

 private:
  ExitCode code_;
  std::string where_;
};

// Input data that cannot be used: malformed files, invalid geometry,
// parameters outside their documented range.
struct InputError : Error {
  InputError(std::string where, const std::string& what) : Error(ExitCode::bad_input, std::move(where), what) {}
};

// A command line that cannot be honoured.
struct UsageError : Error {
  UsageError(std::string where, const std::string& what) : Error(ExitCode::usage, std::move(where), what) {}
};

// An output that cannot be written.
struct WriteError : Error {
  WriteError(std::string where, const std::string& what) : Error(ExitCode::cannot_write, std::move(where), what) {}
};

}  // namespace gf
