// Atomic output: every file a tool writes is first written to a temporary
// name in the same folder, flushed to the disk (fsync), and renamed into
// place only when all outputs of the run are complete, so a run that fails
// before the renames leaves no half-written file and no partial set (a
// rename that fails midway, rare, leaves the files renamed before it, but no
// manifest: see below). A replaced file keeps its permissions. The path "-"
// means standard output.
//
// What a path names decides how it is written:
//   - a regular file or nothing: temporary + rename, as above;
//   - a symbolic link: the file it points to is replaced, the link stays;
//   - a character or block device or a FIFO (/dev/null, a pipe): written
//     through in place, never replaced by a regular file;
//   - a folder or a socket: WriteError.
// Every write, flush, fsync and close is checked; a failure is WriteError
// (exit 3) naming the path, and every temporary of the set is removed.
//
// Temporaries are named ".NAME.gf-tmp-PID-N" (NAME shortened with a hash
// where the whole would pass the file system's name limit). Temporaries of
// the same output left by a run that was killed (its PID gone; a process of
// another PID namespace writing into the same folder counts as gone) are
// removed by the next commit of that output.
//
// A set of several files is consistent for a reader that trusts its last
// file (the manifest, e.g. lod-chain's PREFIX.lod.json): the manifest's old
// version is removed before the first rename and the new one renamed last,
// so a run killed between renames leaves no manifest naming a mixed set.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace gf {

class OutputSet {
 public:
  // Writes a piece of a streamed file.
  using Write = std::function<void(std::string_view)>;
  // Makes a streamed file's bytes, piece by piece, when commit writes it.
  using Producer = std::function<void(const Write&)>;

  // Queues `bytes` for `path` (nothing touches the disk yet).
  void add(std::string path, std::string bytes);
  // Queues a file too large to hold: commit calls `produce`, which hands
  // its bytes to the temporary (or device, or standard output) in pieces,
  // so that they never all sit in memory. Whatever `produce` needs must
  // live until commit; an exception from it fails the set like a write
  // error (every temporary removed) and propagates.
  void add_streamed(std::string path, Producer produce);
  // Writes every queued file to a temporary name, then renames them all.
  // Throws WriteError (exit 3) and removes every temporary on failure.
  void commit();

 private:
  struct File {
    std::string path, bytes;
    Producer produce;  // set for a streamed file
  };
  std::vector<File> files_;
};

// The largest input read whole into memory, bytes.
constexpr std::uint64_t max_input_bytes = std::uint64_t{4} << 30;

// Throws InputError naming `path` unless it is a regular file (or a link to
// one) of at most `max_bytes`: a folder, a FIFO, a device (/dev/zero) or a
// socket is refused before anything is read from it. Returns the size.
std::uint64_t check_input_file(const std::string& path, std::uint64_t max_bytes = max_input_bytes);

// Reads a whole file after check_input_file; throws InputError naming the
// path when it cannot, or when fewer bytes come than the file's size.
std::string read_file(const std::string& path, std::uint64_t max_bytes = max_input_bytes);

// Checked before any work (core/tool.h does it for the flags the tools
// mark): every output is distinct from every other output and from every
// input (the same path, or the same file by device and inode, through links
// and relative paths) -> UsageError (exit 2); an output that is a folder, or
// whose folder is missing or not writable -> WriteError (exit 3). "-" is
// standard output, which only one output may use; devices (/dev/null) may
// be named more than once. `names` are the flags, for the messages.
struct PathUse {
  std::string flag;  // "-o", "--preview"
  std::string path;
};
void check_paths(const std::vector<PathUse>& inputs, const std::vector<PathUse>& outputs);

// Flushes standard output and reports whether everything written to it
// arrived (false on a full disk, a closed descriptor or, with SIGPIPE
// ignored as run_tool does, a broken pipe).
bool flush_stdout();

}  // namespace gf
