#include "io/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>

namespace dmhs {

std::filesystem::path temporary_path_for(const std::filesystem::path& target) {
  return target.parent_path() / fmt::format(".{}.{}.tmp", target.filename().string(), ::getpid());
}

void commit_file(const std::filesystem::path& tmp, const std::filesystem::path& target) {
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(fmt::format("cannot move {} into place: {}", target.string(), ec.message()));
  }
}

void write_text_atomic(const std::filesystem::path& target, const std::string& text) {
  const auto tmp = temporary_path_for(target);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(fmt::format("cannot write {}", tmp.string()));
    out << text;
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("error while writing {}", tmp.string()));
  }
  commit_file(tmp, target);
}

}  // namespace dmhs
