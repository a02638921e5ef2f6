#include "fingerbench/bench/writer_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>
#include <utility>

#include "fingerbench/bench/provenance.hpp"

namespace fingerbench::bench {
namespace {

std::string read_all(int fd) {
  std::string text;
  std::array<char, 512> buffer{};
  off_t offset = 0;
  for (;;) {
    const auto n = pread(fd, buffer.data(), buffer.size(), offset);
    if (n <= 0) break;
    text.append(buffer.data(), static_cast<std::size_t>(n));
    offset += n;
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '\0')) text.pop_back();
  return text;
}

// What the holder wrote into the lock file. It writes right after taking the lock, so an empty
// file means "just taken": wait briefly for the text.
std::string holder_of(int fd) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    std::string text = read_all(fd);
    if (!text.empty()) return text;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return "a process that has not said who it is";
}

bool same_file(int fd, const std::filesystem::path& path) {
  struct stat opened {};
  struct stat named {};
  if (fstat(fd, &opened) != 0 || stat(path.c_str(), &named) != 0) return false;
  return opened.st_dev == named.st_dev && opened.st_ino == named.st_ino;
}

}  // namespace

std::filesystem::path lock_path_of(const std::filesystem::path& database) {
  std::filesystem::path p = database;
  p += ".lock";
  return p;
}

WriterLock WriterLock::acquire(const std::filesystem::path& database, const std::string& purpose) {
  const auto path = lock_path_of(database);
  if (database.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(database.parent_path(), ec);
    if (ec) {
      throw std::runtime_error(database.string() + ": cannot create the folder " +
                               database.parent_path().string() + " (" + ec.message() + ")");
    }
  }
  // A releasing holder unlinks the file before unlocking it, so a lock taken on a file that is
  // no longer at `path` is worthless: open again.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      const int error = errno;
      throw std::runtime_error(database.string() + ": cannot create its lock file " +
                               path.string() + " (" + std::strerror(error) +
                               "): the folder must be writable");
    }
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      if (error == EWOULDBLOCK) {
        const std::string holder = holder_of(fd);
        close(fd);
        throw DatabaseBusy(database.string() + ": another writer has it open (" + holder +
                           "); wait for it to finish, or stop it, then run again");
      }
      close(fd);
      throw std::runtime_error(path.string() + ": cannot lock (" + std::strerror(error) + ")");
    }
    if (!same_file(fd, path)) {
      close(fd);
      continue;
    }
    const std::string text = "pid " + std::to_string(getpid()) + " on host " + host_name() + ", " +
                             purpose + " since " + utc_timestamp() + "\n";
    if (ftruncate(fd, 0) != 0 ||
        pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
      const int error = errno;
      unlink(path.c_str());
      close(fd);
      throw std::runtime_error(path.string() + ": cannot write (" + std::strerror(error) + ")");
    }
    return WriterLock(fd, path);
  }
  throw DatabaseBusy(database.string() + ": its lock file " + path.string() +
                     " keeps being replaced; is another writer starting and stopping?");
}

WriterLock::~WriterLock() { release(); }

WriterLock::WriterLock(WriterLock&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), path_(std::move(other.path_)) {}

WriterLock& WriterLock::operator=(WriterLock&& other) noexcept {
  if (this != &other) {
    release();
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
  }
  return *this;
}

void WriterLock::release() noexcept {
  if (fd_ < 0) return;
  unlink(path_.c_str());  // while still locked: see acquire()
  close(fd_);
  fd_ = -1;
}

void remove_stale_temporaries(const std::filesystem::path& database) {
  const auto folder = database.has_parent_path() ? database.parent_path() : ".";
  const std::string prefix = database.filename().string() + ".tmp-";
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (entry.path().filename().string().starts_with(prefix)) {
      std::error_code ignored;
      std::filesystem::remove(entry.path(), ignored);
    }
  }
}

}  // namespace fingerbench::bench
