#pragma once
// One writer per results database: an exclusive flock(2) on DB.lock, beside the database, held
// for the writer's life. The kernel drops the lock when the process dies (kill -9 included), so a
// crashed run never blocks the next one; a live one refuses every other writer at once, naming
// its PID and host (written into the lock file).
#include <filesystem>
#include <stdexcept>
#include <string>

namespace fingerbench::bench {

// Another process holds the lock; what() names the database, the holder's PID and host.
class DatabaseBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class WriterLock {
 public:
  WriterLock() = default;
  // Takes the lock of `database` (creating DB.lock and its folder as needed) or throws
  // DatabaseBusy without waiting. `purpose` ("sweep", "merge") goes into the lock file.
  static WriterLock acquire(const std::filesystem::path& database, const std::string& purpose);
  ~WriterLock();
  WriterLock(WriterLock&& other) noexcept;
  WriterLock& operator=(WriterLock&& other) noexcept;
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

  bool held() const { return fd_ >= 0; }
  // Removes the lock file and releases the lock (what the destructor does).
  void release() noexcept;

 private:
  WriterLock(int fd, std::filesystem::path path) : fd_(fd), path_(std::move(path)) {}
  int fd_ = -1;
  std::filesystem::path path_;
};

// DB.lock
std::filesystem::path lock_path_of(const std::filesystem::path& database);

// Removes DB.tmp-* (and their -wal/-shm/-journal files): what a killed writer of DB left behind.
// Only the lock holder may call it, since no one else writes such files.
void remove_stale_temporaries(const std::filesystem::path& database);

}  // namespace fingerbench::bench
