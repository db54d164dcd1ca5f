#pragma once
// Atomic output: every file is written under a temporary name in the same
// directory and renamed into place, so an interrupted run never leaves a
// half-written file behind.
#include <filesystem>
#include <string>

namespace dmhs {

/// Temporary path next to `target` (same directory, so rename is atomic).
std::filesystem::path temporary_path_for(const std::filesystem::path& target);
/// Rename `tmp` onto `target`, throwing std::runtime_error on failure.
void commit_file(const std::filesystem::path& tmp, const std::filesystem::path& target);
/// Write text atomically.
void write_text_atomic(const std::filesystem::path& target, const std::string& text);

}  // namespace dmhs
