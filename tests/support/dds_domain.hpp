#pragma once
// A DDS domain of its own for a test process: ctest runs each TEST in its own process, several
// at once, and tests on one domain would hear each other. A domain in [first, first + count) is
// taken by locking a file under the temp directory; the lock goes with the process however it
// ends, so a crashed test never holds a domain.

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace dodge::testing_support {

inline int lockDdsDomain(int first, int count) {
  for (int k = 0; k < count; ++k) {
    const int d = first + static_cast<int>((getpid() + k) % count);
    const std::string path =
        (std::filesystem::temp_directory_path() / ("dodge-dds-domain-" + std::to_string(d) + ".lock")).string();
    const int fd = open(path.c_str(), O_CREAT | O_RDWR, 0644);
    if (fd >= 0 && flock(fd, LOCK_EX | LOCK_NB) == 0) return d;  // fd stays open: the lock is held
    if (fd >= 0) close(fd);
  }
  throw std::runtime_error("every DDS domain " + std::to_string(first) + ".." + std::to_string(first + count - 1) +
                           " is taken by a running test");
}

}  // namespace dodge::testing_support
