#include "foam/foam_tools.hpp"

#include <cstdlib>
#include <stdexcept>
#include <sys/wait.h>

namespace dmhs::foam {

namespace {
const char* kBashrc = "/usr/share/openfoam/etc/bashrc";

int exit_status(int raw) {
  if (raw == -1) return 127;
  if (WIFEXITED(raw)) return WEXITSTATUS(raw);
  return 128 + (WIFSIGNALED(raw) ? WTERMSIG(raw) : 0);
}
}  // namespace

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void require_openfoam() {
  const std::string probe = std::string("bash -c 'source ") + kBashrc + " >/dev/null 2>&1; command -v pimpleFoam' >/dev/null 2>&1";
  if (!std::filesystem::exists(kBashrc) || exit_status(std::system(probe.c_str())) != 0)
    throw std::runtime_error(
        "OpenFOAM not found (expected Debian's openfoam package, v1912, with /usr/share/openfoam/etc/bashrc and "
        "pimpleFoam): install it with `sudo apt-get install openfoam` or run scripts/bootstrap");
}

void require_gmsh() {
  if (exit_status(std::system("command -v gmsh >/dev/null 2>&1")) != 0)
    throw std::runtime_error("gmsh not found: install it with `sudo apt-get install gmsh` or run scripts/bootstrap");
}

int run_shell(const std::filesystem::path& dir, const std::string& command, const std::string& log_name) {
  const std::string line = "cd " + shell_quote(dir.string()) + " && ( " + command + " ) > " + shell_quote(log_name) +
                           " 2>&1";
  return exit_status(std::system(("bash -c " + shell_quote(line)).c_str()));
}

int run_in_openfoam(const std::filesystem::path& dir, const std::string& command, const std::string& log_name) {
  return run_shell(dir, std::string("source ") + kBashrc + " >/dev/null 2>&1; " + command, log_name);
}

}  // namespace dmhs::foam
