// Errors without exceptions: every check returns a status a caller can read.
#pragma once

#include "config.hpp"

#include <cstdint>

TRISTEREO_NAMESPACE_BEGIN

enum class errc : std::uint8_t {
  ok = 0,
  empty_image,          // width or height is zero, or no data
  size_mismatch,        // images of one call disagree in size, or differ from construction
  bad_stride,           // stride smaller than the width
  bad_disparity_range,  // N < 1, N beyond the image, N beyond what the cost types hold
  bad_parameter,        // a penalty, ratio or option outside its documented range
  out_of_memory,        // the one allocation at construction failed
  not_initialized,      // compute() on an object whose construction failed
  io_error,             // a file could not be opened, read or written
  bad_format,           // a file is not what its name or header says
};

// A status is an error code and a static message (never allocated, always printable).
class status {
 public:
  constexpr status() noexcept = default;
  constexpr status(errc code, const char* message) noexcept : code_(code), message_(message) {}

  constexpr bool ok() const noexcept { return code_ == errc::ok; }
  constexpr explicit operator bool() const noexcept { return ok(); }
  constexpr errc code() const noexcept { return code_; }
  constexpr const char* message() const noexcept { return message_; }

 private:
  errc code_ = errc::ok;
  const char* message_ = "ok";
};

inline constexpr const char* to_string(errc code) noexcept {
  switch (code) {
    case errc::ok:
      return "ok";
    case errc::empty_image:
      return "empty image";
    case errc::size_mismatch:
      return "size mismatch";
    case errc::bad_stride:
      return "bad stride";
    case errc::bad_disparity_range:
      return "bad disparity range";
    case errc::bad_parameter:
      return "bad parameter";
    case errc::out_of_memory:
      return "out of memory";
    case errc::not_initialized:
      return "not initialized";
    case errc::io_error:
      return "i/o error";
    case errc::bad_format:
      return "bad format";
  }
  return "unknown error";
}

TRISTEREO_NAMESPACE_END
