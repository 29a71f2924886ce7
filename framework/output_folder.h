// One rule for every command's output folder: checked before any work (creatable, a folder,
// writable, room left), and locked while a command writes its files into it, so that two
// commands writing into one folder take turns instead of mixing their files.
#pragma once

#include <string>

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

}  // namespace lobatto
