#include "framework/output_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "framework/errors.h"

namespace lobatto {

namespace {
// Less than this free in the folder's file system is refused up front (the lunar case's files are
// under 1 MB; a sweep's or a fine mesh's a few).
constexpr double kMinimumFreeBytes = 16.0 * 1024 * 1024;
}  // namespace

void check_output_folder(const std::string& dir, const std::string& flag) {
  namespace fs = std::filesystem;
  const std::string where = flag + " '" + dir + "'";
  if (dir.empty()) throw InputError(flag + " needs a folder name");
  std::error_code ec;
  const auto status = fs::status(dir, ec);
  if (fs::exists(status) && !fs::is_directory(status)) throw InputError(where + " is not a folder");
  if (!fs::exists(status)) {
    fs::create_directories(dir, ec);
    if (ec) throw InputError(where + " cannot be created: " + ec.message());
  }
  // Writable: a probe file, since access() ignores read-only mounts' and ACLs' reasons.
  const std::string probe = dir + "/.lobatto-probe-" + std::to_string(getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) throw InputError(where + " is not writable: " + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
  struct statvfs fsinfo {};
  if (::statvfs(dir.c_str(), &fsinfo) == 0) {
    const double free_bytes = static_cast<double>(fsinfo.f_bavail) * static_cast<double>(fsinfo.f_frsize);
    if (free_bytes < kMinimumFreeBytes)
      throw InputError(where + " has " + std::to_string(static_cast<long long>(free_bytes / 1024)) +
                       " KB free; at least " +
                       std::to_string(static_cast<long long>(kMinimumFreeBytes / 1024)) + " KB are needed");
  }
}

OutputLock::OutputLock(const std::string& dir) {
  const std::string path = dir + "/.lobatto.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError("cannot lock '" + path + "': " + std::strerror(errno));
  while (::flock(fd_, LOCK_EX) != 0) {
    if (errno != EINTR) {
      const std::string reason = std::strerror(errno);
      ::close(fd_);
      throw InputError("cannot lock '" + path + "': " + reason);
    }
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

}  // namespace lobatto
