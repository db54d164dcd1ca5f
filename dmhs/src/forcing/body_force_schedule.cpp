#include "forcing/body_force_schedule.hpp"

#include <cmath>

namespace dmhs {

BodyForceSchedule::BodyForceSchedule(const ResolvedScene& rs)
    : kind_(rs.scene.forcing.kind),
      g0_(rs.derived.g0),
      omega_(rs.derived.omega),
      phase_(rs.scene.forcing.phase),
      target_(rs.scene.forcing.mean_velocity),
      kp_(0),
      ki_(0),
      feed_forward_(0) {
  if (kind_ == ForcingKind::flux_controlled) {
    const double tau = rs.derived.flux_response_time;
    kp_ = 2.0 / tau;
    ki_ = 1.0 / (tau * tau);
    feed_forward_ = rs.derived.g0;
  }
}

double BodyForceSchedule::gx(double t) const {
  switch (kind_) {
    case ForcingKind::constant: return g0_;
    case ForcingKind::sinusoidal: return g0_ * std::sin(omega_ * t + phase_);
    case ForcingKind::flux_controlled: return feed_forward_ + kp_ * error_ + ki_ * integral_;
  }
  return 0;
}

void BodyForceSchedule::observe(double dt, double bulk_velocity) {
  if (kind_ != ForcingKind::flux_controlled) return;
  error_ = target_ - bulk_velocity;
  integral_ += error_ * dt;
}

}  // namespace dmhs
