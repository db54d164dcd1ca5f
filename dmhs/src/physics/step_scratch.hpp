#pragma once
// Scratch memory of the physics terms, shared within a step. A term's per-particle
// scratch (V = m/rho, p/rho^2, the kernel-gradient moments, ...) is dead once its
// apply() returns, so all terms can use one buffer: the resident memory is the
// largest term's need instead of the sum over the terms. The buffer only grows (no
// allocation in a step once the largest term has run).
#include <cstddef>
#include <memory>

namespace dmhs {

class StepScratch {
 public:
  /// At least `count` doubles, valid until the next call (by any term); the contents
  /// are whatever the last user left.
  double* doubles(std::size_t count) {
    if (count > size_) {
      buf_.reset();  // free first: the old contents are not needed
      buf_.reset(new double[count]);
      size_ = count;
    }
    return buf_.get();
  }

 private:
  std::unique_ptr<double[]> buf_;
  std::size_t size_ = 0;
};

}  // namespace dmhs
