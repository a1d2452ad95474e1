#include "foresight/io/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <utility>

#include "foresight/core/error.hpp"
#include "foresight/io/interrupt_cleanup.hpp"

namespace foresight {
namespace fs = std::filesystem;
namespace {

fs::path directory_of(const std::string& path) {
  fs::path dir = fs::path(path).parent_path();
  return dir.empty() ? fs::path(".") : dir;
}

struct Inputs {
  std::mutex mutex;
  std::map<std::pair<dev_t, ino_t>, std::string> files;  // and the flag that named each
};

Inputs& inputs() {
  static Inputs i;
  return i;
}

/// Records the regular file `st` as an input (`what`: the flag that named it, or empty).
void remember_input(const struct stat& st, const std::string& what) {
  if (!S_ISREG(st.st_mode)) return;
  Inputs& in = inputs();
  const std::lock_guard<std::mutex> lock(in.mutex);
  std::string& flag = in.files[{st.st_dev, st.st_ino}];
  if (flag.empty()) flag = what;
}

/// Whether `st` is a file this run reads; `what` is then its flag (or empty).
bool is_input(const struct stat& st, std::string& what) {
  Inputs& in = inputs();
  const std::lock_guard<std::mutex> lock(in.mutex);
  const auto it = in.files.find({st.st_dev, st.st_ino});
  if (it == in.files.end()) return false;
  what = it->second;
  return true;
}

/// Writes `content` to a new temporary beside `path` and syncs it; returns its name.
std::string write_temporary(const std::string& path, const std::string& content) {
  std::string tmp =
      (directory_of(path) / ("." + fs::path(path).filename().string() + ".tmp.XXXXXX")).string();
  const int fd = create_temporary_file(tmp);
  if (fd < 0) throw InputError::in_file(path, std::string("cannot write: ") + std::strerror(errno));
  bool ok = true;
  const char* data = content.data();
  std::size_t left = content.size();
  while (ok && left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ok = false;
      break;
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  ok = (::fsync(fd) == 0) && ok;
  ok = (::close(fd) == 0) && ok;
  if (ok) ok = ::chmod(tmp.c_str(), 0644) == 0;
  if (!ok) {
    const std::string why = std::strerror(errno == 0 ? EIO : errno);
    std::remove(tmp.c_str());
    forget_temporary(tmp);
    throw InputError::in_file(path, "cannot write: " + why);
  }
  return tmp;
}

/// The nearest existing ancestor of `dir` (itself when it exists).
fs::path existing_ancestor(const fs::path& dir) {
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec);
  while (!p.empty() && !fs::exists(p, ec) && p != p.root_path()) p = p.parent_path();
  return p;
}

/// What a path names, whatever its spelling: the device and inode of its nearest existing
/// folder (or of itself when it exists) and the names below that, which do not exist yet.
struct FileIdentity {
  dev_t device = 0;
  ino_t inode = 0;
  std::string rest;
  bool operator==(const FileIdentity& o) const {
    return device == o.device && inode == o.inode && rest == o.rest;
  }
};

FileIdentity identity_of(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(path), ec).lexically_normal();
  if (!p.empty() && !p.has_filename()) p = p.parent_path();  // "a/" names a
  fs::path rest;
  for (;;) {
    struct stat st {};
    if (::stat(p.c_str(), &st) == 0) return {st.st_dev, st.st_ino, rest.string()};
    if (p == p.root_path() || p.empty()) return {0, 0, (p / rest).string()};
    rest = rest.empty() ? p.filename() : p.filename() / rest;
    p = p.parent_path();
  }
}

/// The identities of `path`'s folders, nearest first.
std::vector<FileIdentity> folders_of(const std::string& path) {
  std::vector<FileIdentity> out;
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(path), ec).lexically_normal();
  if (!p.empty() && !p.has_filename()) p = p.parent_path();
  while (p != p.root_path() && !p.empty()) {
    p = p.parent_path();
    out.push_back(identity_of(p.string()));
  }
  return out;
}

}  // namespace

void require_distinct_outputs(const std::vector<OutputPath>& outputs) {
  struct Seen {
    const OutputPath* output;
    FileIdentity id;
    std::vector<FileIdentity> folders;
  };
  std::vector<Seen> seen;
  const auto contains = [](const std::vector<FileIdentity>& v, const FileIdentity& id) {
    return std::find(v.begin(), v.end(), id) != v.end();
  };
  for (const OutputPath& out : outputs) {
    if (out.path.empty()) continue;
    const auto refuse = [&](const std::string& why) {
      return InputError((out.flag.empty() ? "" : out.flag + ": ") + out.path +
                        ": cannot write: " + why);
    };
    struct stat st {};
    if (std::string flag; ::stat(out.path.c_str(), &st) == 0 && is_input(st, flag))
      throw refuse("it is an input of this run" + (flag.empty() ? "" : " (" + flag + ")"));
    Seen now{&out, identity_of(out.path), folders_of(out.path)};
    for (const Seen& other : seen) {
      const OutputPath& o = *other.output;
      const std::string name = o.flag.empty() ? o.path : o.flag + " " + o.path;
      if (now.id == other.id) throw refuse("it is the same file as " + name);
      if (contains(now.folders, other.id))
        throw refuse("it is inside " + name + ", another output");
      if (contains(other.folders, now.id)) throw refuse(name + ", another output, is inside it");
    }
    seen.push_back(std::move(now));
  }
}

void note_input(const std::string& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) remember_input(st, what);
}

void note_input_descriptor(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) == 0) remember_input(st, "");
}

void require_writable(const std::string& path) {
  if (path.empty()) throw InputError("output path is empty");
  const fs::path dir = directory_of(path);
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError::in_file(path, "cannot write: directory " + dir.string() + " does not exist");
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (S_ISLNK(st.st_mode))
      throw InputError::in_file(path, "cannot write: is a symbolic link (give the real path)");
    if (S_ISDIR(st.st_mode)) throw InputError::in_file(path, "cannot write: is a directory");
    if (!S_ISREG(st.st_mode))
      throw InputError::in_file(path,
                                "cannot write: not a regular file (a device, FIFO or socket)");
    if (std::string flag; is_input(st, flag))
      throw InputError::in_file(path, "cannot write: it is an input of this run" +
                                          (flag.empty() ? "" : " (" + flag + ")"));
  }
  if (::access(dir.c_str(), W_OK) != 0)
    throw InputError::in_file(path, "cannot write: directory " + dir.string() + " is not writable");
}

void write_file_atomically(const std::string& path, const std::string& content) {
  StagedOutputs out;
  out.file(path, content);
  out.commit();
}

StagedOutputs::~StagedOutputs() {
  for (const Staged& s : staged_) {
    if (s.temporary.empty()) continue;  // already in place
    std::error_code ec;
    fs::remove_all(s.temporary, ec);
    forget_temporary(s.temporary);
  }
}

void StagedOutputs::file(const std::string& path, const std::string& content) {
  require_writable(path);
  staged_.push_back({write_temporary(path, content), path, false});
}

void require_writable_directory(const std::string& dir) {
  if (dir.empty()) throw InputError("output directory name is empty");
  struct stat st {};
  if (::lstat(dir.c_str(), &st) == 0) {
    if (S_ISLNK(st.st_mode))
      throw InputError::in_file(dir, "cannot write: is a symbolic link (give the real path)");
    if (!S_ISDIR(st.st_mode)) throw InputError::in_file(dir, "cannot write: not a directory");
  }
  const fs::path home = existing_ancestor(dir);
  std::error_code ec;
  if (home.empty() || !fs::is_directory(home, ec) || ::access(home.c_str(), W_OK) != 0)
    throw InputError::in_file(dir,
                              "cannot write: " + home.string() + " is not a writable directory");
}

std::string StagedOutputs::directory(const std::string& dir) {
  require_writable_directory(dir);
  const fs::path home = existing_ancestor(dir);
  std::string tmp = (home / ("." + fs::path(dir).filename().string() + ".tmp.XXXXXX")).string();
  if (!create_temporary_directory(tmp))
    throw InputError::in_file(dir, std::string("cannot write: ") + std::strerror(errno));
  staged_.push_back({tmp, dir, true});
  return tmp;
}

void StagedOutputs::commit() {
  std::vector<std::string> targets;
  for (const Staged& s : staged_) targets.push_back(s.target);
  place_outputs(targets, [&] { commit_now(); });
}

void StagedOutputs::commit_now() {
  for (Staged& s : staged_) {
    std::error_code ec;
    if (!s.directory) {
      if (std::rename(s.temporary.c_str(), s.target.c_str()) != 0)
        throw InputError::in_file(s.target, std::string("cannot write: ") + std::strerror(errno));
    } else if (!fs::exists(s.target, ec)) {
      const fs::path parent = fs::path(s.target).parent_path();
      if (!parent.empty()) fs::create_directories(parent, ec);
      fs::rename(s.temporary, s.target, ec);
      if (ec) throw InputError::in_file(s.target, "cannot write: " + ec.message());
    } else {
      std::vector<fs::path> files;
      for (const fs::directory_entry& e : fs::directory_iterator(s.temporary, ec))
        files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const fs::path& f : files) {
        fs::rename(f, fs::path(s.target) / f.filename(), ec);
        if (ec) throw InputError::in_file(s.target, "cannot write: " + ec.message());
      }
      fs::remove(s.temporary, ec);
    }
    forget_temporary(s.temporary);
    s.temporary.clear();
  }
  staged_.clear();
}

}  // namespace foresight
