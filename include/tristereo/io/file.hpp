// Whole-or-nothing file output: data goes to a temporary file next to the target, which is
// renamed over the target only once everything was written and flushed. A failed write leaves
// no partial file behind. Reads go through a FILE* without exceptions.
#pragma once

#include "../core/config.hpp"

#include <cstdio>
#include <cstring>
#include <string>

#include "../core/status.hpp"

TRISTEREO_NAMESPACE_BEGIN
namespace io {

class atomic_file {
 public:
  explicit atomic_file(const std::string& path) : path_(path), temporary_(path + ".partial") {
    file_ = std::fopen(temporary_.c_str(), "wb");
  }
  atomic_file(const atomic_file&) = delete;
  atomic_file& operator=(const atomic_file&) = delete;
  ~atomic_file() {
    if (file_ != nullptr) {  // never committed: drop the temporary
      std::fclose(file_);
      std::remove(temporary_.c_str());
    }
  }

  bool is_open() const noexcept { return file_ != nullptr; }
  bool write(const void* data, std::size_t bytes) noexcept {
    if (file_ == nullptr || failed_) return false;
    failed_ = std::fwrite(data, 1, bytes, file_) != bytes;
    return !failed_;
  }
  bool write(const char* text) noexcept { return write(text, std::strlen(text)); }

  // Flushes, closes and renames; on any failure removes the temporary and reports it.
  status commit() noexcept {
    if (file_ == nullptr) return {errc::io_error, "cannot create output file"};
    bool ok = !failed_ && std::fflush(file_) == 0;
    ok = std::fclose(file_) == 0 && ok;
    file_ = nullptr;
    if (ok && std::rename(temporary_.c_str(), path_.c_str()) == 0) return {};
    std::remove(temporary_.c_str());
    return {errc::io_error, "cannot write output file"};
  }

 private:
  std::string path_;
  std::string temporary_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
};

// Writes bytes to path whole or not at all.
inline status write_file(const std::string& path, const std::string& bytes) {
  atomic_file f(path);
  if (!f.is_open()) return {errc::io_error, "cannot create output file"};
  f.write(bytes.data(), bytes.size());
  return f.commit();
}

// Reads a whole file into bytes; fails on a missing, unreadable or empty file.
inline status read_file(const std::string& path, std::string& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return {errc::io_error, "cannot open file"};
  bytes.clear();
  char buffer[1 << 16];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) bytes.append(buffer, n);
  const bool bad = std::ferror(f) != 0;
  std::fclose(f);
  if (bad) return {errc::io_error, "cannot read file"};
  if (bytes.empty()) return {errc::bad_format, "file is empty"};
  return {};
}

}  // namespace io
TRISTEREO_NAMESPACE_END
