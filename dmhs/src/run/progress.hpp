#pragma once
// Progress report for long runs: a live line (step, simulated time, ETA) on a
// terminal, a plain line every 5 % otherwise, nothing when quiet.
#include <chrono>
#include <cstdio>

namespace dmhs {

class Progress {
 public:
  enum class Mode { quiet, terminal, lines };
  Progress(Mode mode, double end_time, std::FILE* out = stdout);
  void update(long long step, double t);
  void finish(long long step, double t);
  static Mode detect(bool quiet);

 private:
  Mode mode_;
  double end_time_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_, last_;
  int last_percent_ = -1;
};

}  // namespace dmhs
