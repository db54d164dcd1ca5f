#pragma once
#include <stdexcept>
#include <string>

namespace dmhs {

/// A problem with the scene file: malformed, unknown or missing key, wrong type,
/// value out of its allowed range, or a setting that cannot be stable.
/// The message always names the key (section.key) and what is allowed.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dmhs
