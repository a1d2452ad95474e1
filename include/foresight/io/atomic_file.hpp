#pragma once
/// \file Writing output files so that a failure never leaves half a file behind, the outputs of
/// one run appear together or not at all, and no output replaces an input, a link or a device.
#include <string>
#include <vector>

namespace foresight {

/// Records that this run reads the regular file `path` (its device and inode): an output that
/// is the same file is then refused. The readers call it when they open a file; a front end
/// calls it for the files its flags name (`what`: the flag, for the message).
void note_input(const std::string& path, const std::string& what = "");
/// note_input for the file open as descriptor `fd` (standard input redirected from a file too).
void note_input_descriptor(int fd);

/// Throws InputError naming `path` unless an output can be written there: a new name or an
/// existing regular file (not a symbolic link, a directory, a device or a FIFO), in a writable
/// directory, and not a file this run reads (note_input). Called before long work starts.
void require_writable(const std::string& path);

/// One output of a run: its path (a file or a folder) and the flag that names it (for messages).
struct OutputPath {
  std::string path;
  std::string flag;
};

/// Throws InputError `FLAG: PATH: ...` unless the outputs are distinct files: none is a file this
/// run reads (note_input), none is another, and none lies inside another (a file in a folder
/// output, as --out naming one of the --figures files). Files are told apart by identity, not
/// spelling: an existing path by its device and inode, a new one by its nearest existing folder's
/// and the names below it, so `a/k.csv`, `./a/k.csv` and its absolute path are one. Empty paths
/// (outputs not asked for) are left out. The one check of a run's outputs against each other and
/// its inputs; require_writable checks each (and again when it is written).
void require_distinct_outputs(const std::vector<OutputPath>& outputs);

/// Throws InputError naming `dir` unless an output directory can be made or filled there: an
/// existing directory (not a symbolic link) or a new name whose nearest existing ancestor is a
/// writable directory.
void require_writable_directory(const std::string& dir);

/// Writes `content` to `path` atomically: to a temporary file in the same directory, then
/// renamed over `path`. On any failure the temporary is removed and InputError is thrown
/// naming `path`; `path` itself is untouched.
void write_file_atomically(const std::string& path, const std::string& content);

/// The outputs of one run, staged as temporaries and put in place together by commit(). Until
/// then nothing is visible; a failure (or destruction without commit) removes every temporary.
class StagedOutputs {
 public:
  StagedOutputs() = default;
  ~StagedOutputs();
  StagedOutputs(const StagedOutputs&) = delete;
  StagedOutputs& operator=(const StagedOutputs&) = delete;

  /// Stages `content` for the file `path` (require_writable's checks; written and synced now).
  void file(const std::string& path, const std::string& content);
  /// Stages the directory `dir` (created with its parents at commit() when missing; files of
  /// the same name in an existing one are replaced): returns an empty temporary directory to
  /// fill, on the same file system.
  std::string directory(const std::string& dir);
  /// Puts every staged output in place: the files renamed over their paths, the directories'
  /// files moved into them, with no interrupt in the middle (place_outputs,
  /// interrupt_cleanup.hpp). Throws InputError naming the output that failed.
  void commit();

 private:
  void commit_now();  // commit's renames, which place_outputs (interrupt_cleanup.hpp) runs

  struct Staged {
    std::string temporary;
    std::string target;
    bool directory = false;
  };
  std::vector<Staged> staged_;
};

}  // namespace foresight
