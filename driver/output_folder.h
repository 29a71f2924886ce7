// One rule for every command's output folder: checked before any work (creatable, a folder,
// writable, room left), and locked while a command writes its files into it, so that two
// commands writing into one folder take turns instead of mixing their files.
#pragma once

#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace lobatto {

// Creates `dir` when missing and checks that this process can write files into it with room to
// spare; throws InputError naming `flag`, the folder and the reason (the system's own words).
void check_output_folder(const std::string& dir, const std::string& flag = "--out");

// An exclusive lock on DIR/.lobatto.lock for the object's lifetime (flock: released by the system
// when the process dies). A second writer waits for the first to finish its set of files.
class OutputLock {
 public:
  explicit OutputLock(const std::string& dir);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  int fd_ = -1;
};

// Writes `content` to `path` by a temporary file of this process's own, then a rename; every
// failure (full disk, read-only, a folder in the way) an InputError with the system's reason.
void write_file_atomically(const std::string& path, const std::string& content);
// Files written to temporaries first and renamed into place together by publish(), in the order
// staged: a failure while writing (a full disk) replaces none of them. What is not published is
// removed with the object.
class StagedFiles {
 public:
  StagedFiles() = default;
  ~StagedFiles();
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  void stage(const std::string& path, const std::string& content);  // InputError naming the reason
  void publish();

 private:
  std::vector<std::pair<std::string, std::string>> staged_;  // temporary, final path
};

// FNV-1a, 64 bits, as 16 hex digits: the checksums of the manifests and of the sweep records.
std::string fnv1a64(const std::string& bytes);
// Temporary files (NAME.tmp.PID.N) of writers that died before renaming them: removed.
void remove_orphaned_temporaries(const std::string& dir);

// A command's files written as one set: the folder checked and locked for the object's lifetime,
// the files staged by add() and renamed into place by commit() with MANIFEST last, listing every file with
// its size and checksum ("lobatto-files/1", docs/cli.md). A reader trusts the files only when they match the
// manifest, so a set cut short (a kill, a full disk) or mixed with another run's is seen.
class OutputSet {
 public:
  OutputSet(const std::string& dir, std::string manifest, std::string written_by);
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  void add(const std::string& name, const std::string& content);
  // A file another program wrote into the folder while the set was open (gnuplot's figures).
  void add_written(const std::string& name);
  void commit();

 private:
  std::string dir_, manifest_, written_by_;
  std::unique_ptr<OutputLock> lock_;
  StagedFiles staged_;
  std::vector<std::tuple<std::string, size_t, std::string>> files_;
};

}  // namespace lobatto
