#pragma once
// One rigd per database: an flock(LOCK_EX) on "<database>.lock", taken before anything
// else at start-up and held for the daemon's life (the kernel releases it when the process
// ends, however it ends: a SIGKILLed rigd does not block its restart). The file says who
// holds it ("pid N socket PATH"), for the message of the one refused.
#include <stdexcept>
#include <string>

namespace rig::rigd {

// The lock is held by another process (its note in the message): that rigd owns the stand.
struct InstanceBusy : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class InstanceLock {
 public:
  // Throws InstanceBusy naming the holder (pid, control socket) when another process
  // holds the lock, std::runtime_error saying why when the lock file cannot be opened.
  InstanceLock(const std::string& database, const std::string& socket);
  ~InstanceLock();
  InstanceLock(const InstanceLock&) = delete;
  InstanceLock& operator=(const InstanceLock&) = delete;

  static std::string path_for(const std::string& database) { return database + ".lock"; }

 private:
  int fd_ = -1;
};

}  // namespace rig::rigd
