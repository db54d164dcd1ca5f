#pragma once
// Calling the OpenFOAM and gmsh executables: OpenFOAM v1912 from Debian needs its
// environment (`source /usr/share/openfoam/etc/bashrc`) in the calling shell.
#include <filesystem>
#include <string>

namespace dmhs::foam {

/// Throws std::runtime_error saying how to install OpenFOAM (or gmsh) when missing.
void require_openfoam();
void require_gmsh();

/// Runs `command` (a shell command line) in directory `dir` inside the OpenFOAM
/// environment, stdout and stderr into `dir/log_name`; returns the exit status.
int run_in_openfoam(const std::filesystem::path& dir, const std::string& command, const std::string& log_name);

/// Runs a plain shell command in `dir` with output into `dir/log_name`.
int run_shell(const std::filesystem::path& dir, const std::string& command, const std::string& log_name);

/// Single-quoted for the shell.
std::string shell_quote(const std::string& s);

}  // namespace dmhs::foam
