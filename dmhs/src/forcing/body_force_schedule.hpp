#pragma once
// The body acceleration g(t) along x that drives the channel:
//   constant         g(t) = g
//   sinusoidal       g(t) = g0 sin(2 pi f t + phi)
//   flux_controlled  g(t) = g_ff + Kp e + Ki int e dt,  e = U_target - U_bulk(t),
//                    a PI controller on the bulk (mass-averaged) velocity with
//                    Kp = 2/tau, Ki = 1/tau^2 (critically damped for dU/dt = g - friction)
//                    and the Poiseuille feed-forward g_ff = 3 nu U_target / Z^2.
#include <array>

#include "scene/resolved_scene.hpp"

namespace dmhs {

class BodyForceSchedule {
 public:
  explicit BodyForceSchedule(const ResolvedScene& rs);
  /// Acceleration to apply at time t [m/s^2].
  double gx(double t) const;
  /// Feed the controller the bulk velocity measured at the end of a step of length dt.
  void observe(double dt, double bulk_velocity);
  /// Controller state, for checkpoints.
  std::array<double, 2> state() const { return {integral_, error_}; }
  void set_state(const std::array<double, 2>& s) { integral_ = s[0]; error_ = s[1]; }

 private:
  ForcingKind kind_;
  double g0_, omega_, phase_, target_, kp_, ki_, feed_forward_;
  double integral_ = 0, error_ = 0;
};

}  // namespace dmhs
