#include "run/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

namespace dmhs {

namespace {
std::string hms(double s) {
  if (!(s >= 0) || s > 1e7) return "--";
  const long long v = static_cast<long long>(s + 0.5);
  return v >= 3600 ? fmt::format("{}h{:02}m", v / 3600, (v / 60) % 60) : fmt::format("{}m{:02}s", v / 60, v % 60);
}
}  // namespace

Progress::Progress(Mode mode, double end_time, std::FILE* out)
    : mode_(mode), end_time_(end_time), out_(out), start_(std::chrono::steady_clock::now()), last_(start_) {}

Progress::Mode Progress::detect(bool quiet) {
  if (quiet) return Mode::quiet;
  return ::isatty(::fileno(stdout)) ? Mode::terminal : Mode::lines;
}

void Progress::update(long long step, double t) {
  if (mode_ == Mode::quiet) return;
  const auto now = std::chrono::steady_clock::now();
  const double frac = end_time_ > 0 ? t / end_time_ : 1.0;
  const int percent = static_cast<int>(100 * frac);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = frac > 0 ? elapsed * (1 - frac) / frac : -1;
  if (mode_ == Mode::terminal) {
    if (std::chrono::duration<double>(now - last_).count() < 0.25) return;
    last_ = now;
    fmt::print(out_, "\r  step {:>9}  t = {:.5g} s  ({:5.1f} %)  elapsed {}  ETA {}   ", step, t, 100 * frac,
               hms(elapsed), hms(eta));
    std::fflush(out_);
  } else if (percent / 5 > last_percent_ / 5) {
    last_percent_ = percent;
    fmt::print(out_, "  step {} t = {:.5g} s ({} %) elapsed {} ETA {}\n", step, t, percent, hms(elapsed), hms(eta));
    std::fflush(out_);
  }
}

void Progress::finish(long long step, double t) {
  if (mode_ == Mode::quiet) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  fmt::print(out_, "{}  done: {} steps, t = {:.5g} s in {}\n", mode_ == Mode::terminal ? "\r" : "", step, t,
             hms(elapsed));
}

}  // namespace dmhs
