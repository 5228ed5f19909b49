// The readers under test take a path: each input is written to one temporary file per process
// (under $TMPDIR or /tmp), which is removed at exit.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace fuzz {

class temporary_file {
 public:
  explicit temporary_file(const char* name) {
    const char* dir = std::getenv("TMPDIR");
    path_ = std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/tristereo_" + name +
            "_" + std::to_string(static_cast<long>(::getpid()));
  }
  ~temporary_file() { std::remove(path_.c_str()); }
  // Writes the bytes; false if the file cannot be written (then the input is skipped).
  bool write(const std::uint8_t* data, std::size_t size) const {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (f == nullptr) return false;
    const bool ok = std::fwrite(data, 1, size, f) == size;
    return std::fclose(f) == 0 && ok;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace fuzz
