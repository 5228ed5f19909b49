// One allocation at construction, carved into named, aligned spans.
//
// A pipeline describes its buffers twice with the same code: first against a workspace with no
// memory (which only adds up the sizes), then against the real block. So the size can never
// drift from the layout, and compute() never allocates.
#pragma once

#include "config.hpp"

#include <cstddef>
#include <cstdint>

#include "memory.hpp"
#include "status.hpp"

TRISTEREO_NAMESPACE_BEGIN

class workspace {
 public:
  // A sizing workspace: take() returns nullptr and only counts bytes.
  workspace() noexcept = default;
  // A workspace over caller memory (firmware: a static block); it must be cache-line aligned.
  workspace(std::byte* memory, std::size_t bytes) noexcept : base_(memory), capacity_(bytes) {}

  template <class T>
  T* take(std::size_t count) noexcept {
    const std::size_t offset = round_up(used_, cache_line);
    const std::size_t bytes = round_up(count * sizeof(T), cache_line);
    used_ = offset + bytes;
    if (base_ == nullptr || used_ > capacity_) return nullptr;
    return reinterpret_cast<T*>(base_ + offset);
  }

  std::size_t used() const noexcept { return used_; }
  bool sizing() const noexcept { return base_ == nullptr; }
  bool overflowed() const noexcept { return base_ != nullptr && used_ > capacity_; }

 private:
  std::byte* base_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t used_ = 0;
};

namespace detail {

// One allocation (or caller memory) for a stage or pipeline object whose layout(workspace&)
// describes its buffers: sized by a first pass over a sizing workspace, placed by a second.
// Every constructor that allocates (or takes caller memory) uses these two; `what` is the
// status message when the memory is missing or too small.
template <class Stage>
status allocate_stage(Stage& stage, aligned_buffer& memory, const char* what) noexcept {
  workspace sizing;
  stage.layout(sizing);
  if (!memory.reset(sizing.used())) return {errc::out_of_memory, what};
  workspace ws(memory.data(), memory.size());
  stage.layout(ws);
  return {};
}
template <class Stage>
status place_stage(Stage& stage, std::byte* memory, std::size_t bytes, const char* what) noexcept {
  if (reinterpret_cast<std::uintptr_t>(memory) % cache_line != 0)
    return {errc::bad_parameter, "memory must be aligned to 64 bytes (cache_line)"};
  workspace ws(memory, bytes);
  if (!stage.layout(ws) || ws.overflowed()) return {errc::out_of_memory, what};
  return {};
}

}  // namespace detail

TRISTEREO_NAMESPACE_END
