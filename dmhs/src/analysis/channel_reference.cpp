#include "analysis/channel_reference.hpp"

#include <memory>

#include "exact/channel_exact.hpp"

namespace dmhs {

std::optional<ChannelReference> channel_reference(const ResolvedScene& rs) {
  const auto& s = rs.scene;
  const auto& d = rs.derived;
  const exact::ChannelFluid cf{s.channel.half_width, d.nu};
  const bool rest = s.initial.velocity == InitialVelocity::rest;
  switch (s.forcing.kind) {
    case ForcingKind::constant:
      if (rest) {
        auto e = std::make_shared<exact::PoiseuilleStartup>(cf, d.g0);
        return ChannelReference{"poiseuille_startup", [e](double y, double t) { return e->velocity(y, t); },
                                [e](double t) { return e->wall_shear_rate(t); }};
      } else {
        auto e = std::make_shared<exact::SteadyPoiseuille>(cf, d.g0);
        return ChannelReference{"poiseuille_steady", [e](double y, double) { return e->velocity(y); },
                                [e](double) { return e->wall_shear_rate(); }};
      }
    case ForcingKind::sinusoidal:
      if (rest) {
        auto e = std::make_shared<exact::WomersleyStartup>(cf, d.g0, d.omega, s.forcing.phase);
        return ChannelReference{"womersley_startup", [e](double y, double t) { return e->velocity(y, t); },
                                [e](double t) { return e->wall_shear_rate(t); }};
      } else {
        auto e = std::make_shared<exact::WomersleyPeriodic>(cf, d.g0, d.omega, s.forcing.phase);
        return ChannelReference{"womersley_periodic", [e](double y, double t) { return e->velocity(y, t); },
                                [e](double t) { return e->wall_shear_rate(t); }};
      }
    case ForcingKind::flux_controlled:
      if (!rest) {
        auto e = std::make_shared<exact::SteadyPoiseuille>(cf, d.g0);
        return ChannelReference{"poiseuille_steady_flux", [e](double y, double) { return e->velocity(y); },
                                [e](double) { return e->wall_shear_rate(); }};
      }
      return std::nullopt;
  }
  return std::nullopt;
}

std::function<double(double)> initial_profile(const ResolvedScene& rs) {
  // At rest; and for a file, which the run applies after building the particles.
  if (rs.scene.initial.velocity != InitialVelocity::developed) return [](double) { return 0.0; };
  auto ref = channel_reference(rs);
  auto v = ref->velocity;
  return [v](double y) { return v(y, 0.0); };
}

}  // namespace dmhs
