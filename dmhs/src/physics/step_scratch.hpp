#pragma once
// Scratch memory of the physics terms, shared within a step. A term's per-particle
// scratch (V = m/rho, p/rho^2, the kernel-gradient moments, ...) is dead once its
// apply() returns, so all terms can use one buffer: the resident memory is the
// largest term's need instead of the sum over the terms. Between steps the same
// buffer holds the re-sorting's order and copy (Simulation::update_neighbors). The
// buffer only grows (no allocation in a step once the largest term has run).
#include <cstddef>
#include <cstdint>
#include <new>
#include <utility>

namespace dmhs {

class StepScratch {
 public:
  StepScratch() = default;
  StepScratch(const StepScratch&) = delete;
  StepScratch& operator=(const StepScratch&) = delete;
  StepScratch(StepScratch&& o) noexcept : buf_(std::exchange(o.buf_, nullptr)), size_(std::exchange(o.size_, 0)) {}
  StepScratch& operator=(StepScratch&& o) noexcept {
    std::swap(buf_, o.buf_);
    std::swap(size_, o.size_);
    return *this;
  }
  ~StepScratch() { ::operator delete(buf_); }

  /// At least `count` doubles, valid until the next call (by any user); the contents
  /// are whatever the last user left.
  double* doubles(std::size_t count) { return static_cast<double*>(bytes(count * sizeof(double))); }
  /// The same buffer as `count` doubles followed by `indices` 32-bit indices.
  std::uint32_t* indices_after(std::size_t count, std::size_t indices) {
    return reinterpret_cast<std::uint32_t*>(static_cast<char*>(bytes(count * sizeof(double) + indices * sizeof(std::uint32_t))) +
                                            count * sizeof(double));
  }

 private:
  // Untyped storage (operator new): the users' trivial objects begin their lifetime in it.
  void* bytes(std::size_t n) {
    if (n > size_) {
      ::operator delete(buf_);  // free first: the old contents are not needed
      buf_ = nullptr;
      buf_ = ::operator new(n);
      size_ = n;
    }
    return buf_;
  }
  void* buf_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace dmhs
