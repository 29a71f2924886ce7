#include "driver/output_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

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

namespace {
std::string stage_file(const std::string& path, const std::string& content) {
  // A temporary name of this process's own (two writers of one file never share one), removed
  // on every failure; every failure an InputError with the system's reason.
  static std::atomic<unsigned> counter{0};
  const std::string tmp = path + ".tmp." + std::to_string(getpid()) + "." + std::to_string(counter++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError("cannot write '" + path + "': " + std::strerror(errno));
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string reason = std::strerror(n < 0 ? errno : ENOSPC);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw InputError("cannot write '" + path + "': " + reason);
    }
    done += static_cast<size_t>(n);
  }
  if (::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw InputError("cannot write '" + path + "': " + reason);
  }
  return tmp;
}
}  // namespace

StagedFiles::~StagedFiles() {
  for (const auto& [tmp, path] : staged_) ::unlink(tmp.c_str());
}

void StagedFiles::stage(const std::string& path, const std::string& content) {
  staged_.emplace_back(stage_file(path, content), path);
}

void StagedFiles::publish() {
  while (!staged_.empty()) {
    const auto [tmp, path] = staged_.front();
    if (::rename(tmp.c_str(), path.c_str()) != 0)
      throw InputError("cannot write '" + path + "': " + std::strerror(errno));  // the rest: ~StagedFiles
    staged_.erase(staged_.begin());
  }
}

void write_file_atomically(const std::string& path, const std::string& content) {
  StagedFiles file;
  file.stage(path, content);
  file.publish();
}

std::string fnv1a64(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

// Temporary files (NAME.tmp.PID.N) of writers that died before renaming them (SIGKILL, a power
// cut): removed by the next writer, under the folder's lock.
void remove_orphaned_temporaries(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const auto at = name.rfind(".tmp.");
    if (at == std::string::npos) continue;
    const long pid = std::strtol(name.c_str() + at + 5, nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
      std::filesystem::remove(e.path(), ec);
  }
}

OutputSet::OutputSet(const std::string& dir, std::string manifest, std::string written_by)
    : dir_(dir), manifest_(std::move(manifest)), written_by_(std::move(written_by)) {
  check_output_folder(dir_);
  lock_ = std::make_unique<OutputLock>(dir_);
  remove_orphaned_temporaries(dir_);
  // Until commit() writes it again, no manifest: a set cut short is never taken for a whole one.
  std::error_code ec;
  std::filesystem::remove(dir_ + "/" + manifest_, ec);
}

OutputSet::~OutputSet() = default;

void OutputSet::add(const std::string& name, const std::string& content) {
  staged_.stage(dir_ + "/" + name, content);
  files_.emplace_back(name, content.size(), fnv1a64(content));
}

void OutputSet::add_written(const std::string& name) {
  std::ifstream f(dir_ + "/" + name, std::ios::binary);
  std::ostringstream bytes;
  bytes << f.rdbuf();
  if (!f) throw InputError("cannot read back '" + dir_ + "/" + name + "'");
  files_.emplace_back(name, bytes.str().size(), fnv1a64(bytes.str()));
}

void OutputSet::commit() {
  nlohmann::json files = nlohmann::json::object();
  for (const auto& [name, bytes, checksum] : files_) files[name] = {{"bytes", bytes}, {"fnv1a64", checksum}};
  const nlohmann::json m = {{"format", "lobatto-files/1"}, {"written_by", written_by_}, {"files", files}};
  staged_.stage(dir_ + "/" + manifest_, m.dump(1) + "\n");
  staged_.publish();
}

}  // namespace lobatto
