#include "io/checkpoint.hpp"

#include <fmt/format.h>

#include <cstring>
#include <fstream>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace dmhs {

namespace {

// Format version in the last byte: 6 since the wall-only fields moved to the wall
// table (ParticleSet::wall_slot, wall); 7 since the set keeps neither the fluid's
// continuity velocity w (the walls' is in the wall table) nor the shear stress tau.
constexpr char kMagic[8] = {'D', 'M', 'H', 'S', 'C', 'K', 'P', '7'};

struct Writer {
  std::ofstream& o;
  template <class T>
  void pod(const T& v) { o.write(reinterpret_cast<const char*>(&v), sizeof(T)); }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    o.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
};

struct Reader {
  std::ifstream& i;
  std::string path;
  template <class T>
  T pod() {
    T v{};
    i.read(reinterpret_cast<char*>(&v), sizeof(T));
    if (!i) throw std::runtime_error(fmt::format("{}: truncated checkpoint", path));
    return v;
  }
  template <class T>
  std::vector<T> vec() {
    const auto n = pod<std::uint64_t>();
    if (n > (1ULL << 34)) throw std::runtime_error(fmt::format("{}: corrupt checkpoint", path));
    std::vector<T> v(n);
    i.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
    if (!i) throw std::runtime_error(fmt::format("{}: truncated checkpoint", path));
    return v;
  }
  std::string str() {
    auto v = vec<char>();
    return std::string(v.begin(), v.end());
  }
};

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const CheckpointData& c) {
  const auto tmp = temporary_path_for(path);
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    if (!o) throw std::runtime_error(fmt::format("cannot write {}", tmp.string()));
    Writer w{o};
    o.write(kMagic, sizeof kMagic);
    w.str(c.scene_fingerprint);
    w.pod(c.time);
    w.pod(c.step);
    w.pod(c.forcing_state);
    w.pod(c.next_snapshot);
    w.pod(c.next_reference);
    w.pod(c.next_probe_time);
    w.pod(c.next_checkpoint_time);
    w.pod(static_cast<std::uint64_t>(c.probe_columns.size()));
    for (const auto& s : c.probe_columns) w.str(s);
    w.pod(static_cast<std::uint64_t>(c.probe_rows.size()));
    for (const auto& r : c.probe_rows) w.vec(r);
    w.pod(static_cast<std::uint64_t>(c.pvd_entries.size()));
    for (const auto& [t, f] : c.pvd_entries) {
      w.pod(t);
      w.str(f);
    }
    w.str(c.records_json);
    ParticleSet ps = c.particles;
    ps.for_each_real_array([&](std::vector<double>& v) { w.vec(v); });
    w.vec(ps.phase);
    w.vec(ps.id);
    w.vec(ps.wall_slot);
    ps.wall.for_each_array([&](const std::vector<double>& v) { w.vec(v); });
    w.vec(c.leaflet_state);
    if (!o) throw std::runtime_error(fmt::format("error while writing {}", tmp.string()));
  }
  commit_file(tmp, path);
}

CheckpointData read_checkpoint(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: no checkpoint to resume from", path.string()));
  char magic[8];
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kMagic, sizeof magic - 1) != 0)
    throw std::runtime_error(fmt::format("{}: not a dmhs checkpoint", path.string()));
  if (magic[7] != kMagic[7])
    throw std::runtime_error(fmt::format("{}: checkpoint format {} written by another dmhs version; this one reads "
                                         "format {} -- run the scene again from its start (without --resume)",
                                         path.string(), magic[7], kMagic[7]));
  Reader r{in, path.string()};
  CheckpointData c;
  c.scene_fingerprint = r.str();
  c.time = r.pod<double>();
  c.step = r.pod<long long>();
  c.forcing_state = r.pod<std::array<double, 2>>();
  c.next_snapshot = r.pod<long long>();
  c.next_reference = r.pod<long long>();
  c.next_probe_time = r.pod<double>();
  c.next_checkpoint_time = r.pod<double>();
  const auto nc = r.pod<std::uint64_t>();
  for (std::uint64_t k = 0; k < nc; ++k) c.probe_columns.push_back(r.str());
  const auto nr = r.pod<std::uint64_t>();
  for (std::uint64_t k = 0; k < nr; ++k) c.probe_rows.push_back(r.vec<double>());
  const auto np = r.pod<std::uint64_t>();
  for (std::uint64_t k = 0; k < np; ++k) {
    const double t = r.pod<double>();
    c.pvd_entries.emplace_back(t, r.str());
  }
  c.records_json = r.str();
  c.particles.for_each_real_array([&](std::vector<double>& v) { v = r.vec<double>(); });
  c.particles.phase = r.vec<Phase>();
  c.particles.id = r.vec<std::int32_t>();
  c.particles.wall_slot = r.vec<std::int32_t>();
  c.particles.wall.for_each_array([&](std::vector<double>& v) { v = r.vec<double>(); });
  const ParticleSet& ps = c.particles;
  const std::size_t nw = ps.wall.size();
  bool consistent = ps.wall_slot.size() == ps.size() && ps.phase.size() == ps.size() && ps.id.size() == ps.size() &&
                    ps.wall.ny.size() == nw && ps.wall.depth.size() == nw && ps.wall.face.size() == nw &&
                    ps.wall.wx.size() == nw && ps.wall.wy.size() == nw;
  for (std::size_t i = 0; consistent && i < ps.size(); ++i)
    consistent = ps.wall_slot[i] < static_cast<std::int64_t>(nw) && (ps.phase[i] != Phase::wall || ps.wall_slot[i] >= 0);
  if (!consistent) throw std::runtime_error(fmt::format("{}: corrupt checkpoint (particle arrays of different sizes, or a wall without its wall fields)", path.string()));
  c.leaflet_state = r.vec<double>();
  return c;
}

}  // namespace dmhs
