#include "core/output.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>

#include "core/error.h"

namespace gf {

namespace {

namespace fs = std::filesystem;

std::string errno_text() { return std::strerror(errno); }

// Follows a chain of symbolic links to the path it ends at (which may not
// exist yet: a dangling link names the file to create).
std::string follow_links(const std::string& path) {
  std::string p = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    std::error_code ec;
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) throw WriteError(path, "cannot read the link: " + ec.message());
    p = target.is_absolute() ? target.string() : (fs::path(p).parent_path() / target).string();
  }
  throw WriteError(path, "too many levels of symbolic links");
}

std::string folder_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::size_t name_limit(const std::string& folder) {
  const long n = pathconf(folder.c_str(), _PC_NAME_MAX);
  return n > 0 ? static_cast<std::size_t>(n) : 255;
}

// ".NAME.gf-tmp-" without the PID; NAME is shortened with a hash of the
// whole where the temporary name would pass the folder's name limit.
std::string temp_prefix(const std::string& target) {
  const std::string folder = folder_of(target), name = fs::path(target).filename().string();
  const std::size_t room = name_limit(folder) - std::string(". .gf-tmp-").size() - 20;  // 20: "PID-N"
  std::string stem = name;
  if (stem.size() > room) {
    char hash[17];
    std::snprintf(hash, sizeof hash, "%016zx", std::hash<std::string>{}(name));
    stem = name.substr(0, room - 17) + "~" + hash;
  }
  return (fs::path(folder) / ("." + stem + ".gf-tmp-")).string();
}

// Removes temporaries of `target` whose writer is gone (killed runs).
void remove_stale_temporaries(const std::string& target) {
  const std::string prefix = temp_prefix(target);
  const std::string folder = folder_of(target), stem = fs::path(prefix).filename().string();
  DIR* dir = opendir(folder.c_str());
  if (!dir) return;
  while (const dirent* entry = readdir(dir)) {
    const std::string name = entry->d_name;
    if (name.size() <= stem.size() || name.compare(0, stem.size(), stem) != 0) continue;
    std::string pid_text = name.substr(stem.size());  // "PID-N"
    pid_text = pid_text.substr(0, pid_text.find('-'));
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos || pid_text.size() > 9)
      continue;
    const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
    if (pid != getpid() && kill(pid, 0) != 0 && errno == ESRCH) unlink((fs::path(folder) / name).c_str());
  }
  closedir(dir);
}

void write_all(int fd, std::string_view bytes, const std::string& where) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw WriteError(where, "cannot write: " + (n < 0 ? errno_text() : std::string("nothing written")));
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

enum class Kind { standard_output, replace, through };

struct Planned {
  Kind kind = Kind::replace;
  std::string target;  // the file written or replaced (links followed)
  std::string temp;    // Kind::replace: the temporary, "" once renamed
};

Planned plan(const std::string& path) {
  Planned p;
  if (path == "-") {
    p.kind = Kind::standard_output;
    return p;
  }
  p.target = follow_links(path);
  struct stat st {};
  if (stat(p.target.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw WriteError(path, "is a folder");
    if (S_ISSOCK(st.st_mode)) throw WriteError(path, "is a socket, which cannot be written to");
    if (!S_ISREG(st.st_mode)) p.kind = Kind::through;
  }
  return p;
}

// Writes the temporary of a planned replacement: created exclusively,
// written, flushed to the disk and closed, each step checked.
void write_temporary(Planned& p, const std::string& path, const OutputSet::Producer& bytes) {
  remove_stale_temporaries(p.target);
  static unsigned counter = 0;  // temporaries of this process never meet
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    p.temp = temp_prefix(p.target) + std::to_string(getpid()) + "-" + std::to_string(counter++);
    fd = open(p.temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    const std::string why = errno_text();
    p.temp.clear();
    throw WriteError(path, "cannot write: " + why);
  }
  try {
    // A file replaced keeps its permissions (and, where allowed, its owner).
    struct stat old {};
    if (stat(p.target.c_str(), &old) == 0 && S_ISREG(old.st_mode)) {
      if (fchmod(fd, old.st_mode & 07777) != 0) throw WriteError(path, "cannot keep the file's mode: " + errno_text());
      if (fchown(fd, old.st_uid, old.st_gid) != 0) {
        // Not the owner: the new file is ours, as any rewrite by us would be.
      }
    }
    bytes([&](std::string_view piece) { write_all(fd, piece, path); });
    if (fsync(fd) != 0 && errno != EINVAL && errno != EROFS)
      throw WriteError(path, "cannot flush to the disk: " + errno_text());
  } catch (...) {
    close(fd);
    throw;
  }
  if (close(fd) != 0) throw WriteError(path, "cannot write: " + errno_text());
}

// Writes into a device, FIFO or socket where it stands. A FIFO without a
// reader is an error, not a wait.
void write_through(const Planned& p, const std::string& path, const OutputSet::Producer& bytes) {
  const int fd = open(p.target.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const std::string why = errno == ENXIO ? std::string("nobody reads this FIFO") : errno_text();
    throw WriteError(path, "cannot write: " + why);
  }
  const int flags = fcntl(fd, F_GETFL);
  if (flags >= 0) fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  try {
    bytes([&](std::string_view piece) { write_all(fd, piece, path); });
  } catch (...) {
    close(fd);
    throw;
  }
  if (close(fd) != 0) throw WriteError(path, "cannot write: " + errno_text());
}

void sync_folder(const std::string& target) {
  const int fd = open(folder_of(target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  fsync(fd);  // best effort: the renames are done, the data is on disk
  close(fd);
}

}  // namespace

void OutputSet::add(std::string path, std::string bytes) { files_.push_back({std::move(path), std::move(bytes), {}}); }

void OutputSet::add_streamed(std::string path, Producer produce) {
  files_.push_back({std::move(path), {}, std::move(produce)});
}

void OutputSet::commit() {
  std::vector<Planned> planned;
  auto cleanup = [&] {
    for (const Planned& p : planned)
      if (!p.temp.empty()) unlink(p.temp.c_str());
  };
  // A file's bytes as a producer: its own, or the string's in one piece.
  auto bytes_of = [](const File& f) -> Producer {
    if (f.produce) return f.produce;
    return [&f](const Write& write) { write(f.bytes); };
  };
  try {
    for (const File& f : files_) {
      Planned p = plan(f.path);
      for (std::size_t i = 0; i < planned.size(); ++i)
        if (p.kind == Kind::replace && planned[i].kind == Kind::replace && planned[i].target == p.target)
          throw WriteError(f.path, "is also where " + files_[i].path + " goes: two outputs on one file");
      planned.push_back(std::move(p));
      if (planned.back().kind == Kind::replace) write_temporary(planned.back(), f.path, bytes_of(f));
    }
    for (std::size_t i = 0; i < files_.size(); ++i) {
      const File& f = files_[i];
      if (planned[i].kind == Kind::through) write_through(planned[i], f.path, bytes_of(f));
      if (planned[i].kind != Kind::standard_output) continue;
      errno = 0;
      bool ok = true;
      bytes_of(f)([&](std::string_view piece) {
        ok = ok && std::fwrite(piece.data(), 1, piece.size(), stdout) == piece.size();
      });
      if (!flush_stdout() || !ok)
        throw WriteError("standard output", "cannot write: " + (errno ? errno_text() : std::string("closed or full")));
    }
    // The manifest (the last file of a set) goes first and comes back last.
    if (files_.size() > 1 && planned.back().kind == Kind::replace && unlink(planned.back().target.c_str()) != 0 &&
        errno != ENOENT)
      throw WriteError(files_.back().path, "cannot remove the old manifest before the set: " + errno_text());
    for (std::size_t i = 0; i < files_.size(); ++i) {
      Planned& p = planned[i];
      if (p.kind != Kind::replace) continue;
      if (std::rename(p.temp.c_str(), p.target.c_str()) != 0)
        throw WriteError(files_[i].path, "cannot rename into place: " + errno_text());
      p.temp.clear();
    }
  } catch (...) {
    cleanup();
    throw;
  }
  for (const Planned& p : planned)
    if (p.kind == Kind::replace) sync_folder(p.target);
  files_.clear();
}

std::uint64_t check_input_file(const std::string& path, std::uint64_t max_bytes) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) throw InputError(path, "cannot read: no such file");
    throw InputError(path, "cannot read: " + errno_text());
  }
  if (S_ISDIR(st.st_mode)) throw InputError(path, "cannot read: is a folder");
  if (!S_ISREG(st.st_mode)) throw InputError(path, "cannot read: not a regular file (a device, FIFO or socket)");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes)
    throw InputError(
        path, "cannot read: " + std::to_string(size) + " bytes, more than the limit of " + std::to_string(max_bytes));
  return size;
}

std::string read_file(const std::string& path, std::uint64_t max_bytes) {
  const std::uint64_t size = check_input_file(path, max_bytes);
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, "cannot open: " + errno_text());
  std::string bytes(size, '\0');
  std::size_t got = 0;
  while (got < size) {
    const ssize_t n = ::read(fd, bytes.data() + got, size - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string why = errno_text();
      close(fd);
      throw InputError(path, "cannot read: " + why);
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  close(fd);
  if (got != size)
    throw InputError(path, "cannot read: the file ended after " + std::to_string(got) + " of " + std::to_string(size) +
                               " bytes (it changed while read?)");
  return bytes;
}

namespace {

// What identifies a path: its device and inode where it exists (links
// followed), else its absolute normal form.
struct Identity {
  bool exists = false, device = false;
  dev_t dev = 0;
  ino_t ino = 0;
  std::string normal;
  bool same(const Identity& o) const {
    if (exists != o.exists) return false;
    return exists ? dev == o.dev && ino == o.ino : normal == o.normal;
  }
};

Identity identify(const std::string& path) {
  Identity id;
  struct stat st {};
  if (stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.device = !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
    id.dev = st.st_dev;
    id.ino = st.st_ino;
  } else {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
    id.normal = ec ? fs::absolute(path).lexically_normal().string() : p.string();
  }
  return id;
}

}  // namespace

void check_paths(const std::vector<PathUse>& inputs, const std::vector<PathUse>& outputs) {
  std::vector<std::pair<const PathUse*, Identity>> outs;
  const PathUse* stdout_user = nullptr;
  for (const PathUse& o : outputs) {
    if (o.path.empty()) continue;
    if (o.path == "-") {
      if (stdout_user)
        throw UsageError(o.flag, "standard output is already the output of " + stdout_user->flag + "; give a file");
      stdout_user = &o;
      continue;
    }
    const std::string target = follow_links(o.path);
    struct stat st {};
    const bool exists = stat(target.c_str(), &st) == 0;
    if (exists && S_ISDIR(st.st_mode)) throw WriteError(o.path, "is a folder");
    const bool through = exists && !S_ISREG(st.st_mode);
    if (!through) {
      const std::string folder = folder_of(target);
      struct stat fst {};
      if (stat(folder.c_str(), &fst) != 0)
        throw WriteError(
            o.path, "cannot write: the folder " + folder + (errno == ENOENT ? " does not exist" : ": " + errno_text()));
      if (!S_ISDIR(fst.st_mode)) throw WriteError(o.path, "cannot write: " + folder + " is not a folder");
      if (access(folder.c_str(), W_OK) != 0)
        throw WriteError(o.path, "cannot write: the folder " + folder + " is not writable");
      if (fs::path(target).filename().string().size() > name_limit(folder))
        throw WriteError(o.path, "cannot write: the name is longer than the file system allows");
    }
    Identity id = identify(target);
    for (const auto& [other, other_id] : outs)
      if (!id.device && id.same(other_id))
        throw UsageError(o.flag,
                         "'" + o.path + "' is also the output of " + other->flag + "; give each output its own file");
    outs.emplace_back(&o, std::move(id));
  }
  for (const PathUse& in : inputs) {
    if (in.path.empty() || in.path == "-") continue;
    const Identity id = identify(follow_links(in.path));
    for (const auto& [o, out_id] : outs)
      if (!out_id.device && out_id.same(id))
        throw UsageError(o->flag,
                         "'" + o->path + "' is the input of " + in.flag + "; writing it would destroy the input");
  }
}

bool flush_stdout() { return std::fflush(stdout) == 0 && !std::ferror(stdout); }

}  // namespace gf
