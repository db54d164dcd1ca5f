// The cell-list Verlet list finds exactly the pairs a brute-force periodic search finds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <map>
#include <set>
#include <vector>

#include <omp.h>

#include "neighbors/neighbor_list.hpp"

using namespace dmhs;

namespace {
/// n particles uniformly in [0, L) x [y0, y1), every wall_every-th a wall particle.
ParticleSet random_particles(std::size_t n, std::mt19937_64& rng, double L, double y0, double y1,
                             std::size_t wall_every) {
  std::uniform_real_distribution<double> ux(0, L), uy(y0, y1);
  ParticleSet ps;
  ps.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    ps.x[i] = ux(rng);
    ps.y[i] = uy(rng);
    ps.phase[i] = i % wall_every == 0 ? Phase::wall : Phase::fluid;
    ps.id[i] = static_cast<int>(i);
  }
  return ps;
}

/// All rows of nl, entry by entry (begin(0) to end(n-1)).
std::vector<std::uint32_t> all_rows(const NeighborList& nl, std::size_t n) {
  std::vector<std::uint32_t> r;
  for (std::size_t i = 0; i < n; ++i)
    nl.for_each_entry(i, nl.begin(i), nl.end(i), [&](std::uint32_t, std::uint32_t j) { r.push_back(j); });
  return r;
}

/// Every row of nl against a brute-force periodic search within rc + skin, and the
/// total entry count.
void expect_brute_force_rows(const ParticleSet& ps, const NeighborList& nl, double L, double r_search) {
  std::size_t total = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    std::set<std::uint32_t> expect, got;
    for (std::size_t j = 0; j < ps.size(); ++j) {
      if (i == j || (ps.phase[i] == Phase::wall && ps.phase[j] == Phase::wall)) continue;
      double dx = ps.x[i] - ps.x[j];
      dx -= L * std::round(dx / L);
      const double dy = ps.y[i] - ps.y[j];
      if (dx * dx + dy * dy < r_search * r_search) expect.insert(static_cast<std::uint32_t>(j));
    }
    for (auto k = nl.begin(i); k < nl.end(i); ++k) got.insert(nl.neighbor(i, k));
    ASSERT_EQ(got, expect) << "particle " << i;
    ASSERT_EQ(nl.end(i) - nl.begin(i), got.size()) << "particle " << i << " lists a neighbour twice";
    total += got.size();
  }
  EXPECT_EQ(nl.pairs(), total);
}
/// listed[i n + j] = 1 for every pair (i, j) in nl's rows (both orders).
std::vector<char> listed_pairs(const NeighborList& nl, std::size_t n) {
  std::vector<char> listed(n * n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (auto k = nl.begin(i); k < nl.end(i); ++k) {
      const std::uint32_t j = nl.neighbor(i, k);
      listed[i * n + j] = listed[j * n + i] = 1;
    }
  return listed;
}

/// Reports a drift of dt = 1 with velocities (tx, ty) cell by cell, as the integrator
/// does: each build cell's fluid velocity box (centre, half diagonal).
void report_cell_drifts(NeighborList& nl, const ParticleSet& ps, const std::vector<double>& tx,
                        const std::vector<double>& ty) {
  for (std::uint32_t c = 0; c < nl.cells(); ++c) {
    double a = 1e9, b = -1e9, e = 1e9, f = -1e9;
    for (std::uint32_t i = nl.cell_begin(c); i < nl.cell_end(c); ++i) {
      if (ps.phase[i] != Phase::fluid) continue;
      a = std::min(a, tx[i]);
      b = std::max(b, tx[i]);
      e = std::min(e, ty[i]);
      f = std::max(f, ty[i]);
    }
    if (a <= b) nl.add_cell_drift(c, 1.0, 0.5 * (a + b), 0.5 * (e + f), 0.5 * std::hypot(b - a, f - e) * (1 + 1e-12) + 1e-18);
  }
}
}  // namespace

TEST(NeighborList, MatchesBruteForceWithPeriodicX) {
  const double L = 1.0, ylo = -0.5, yhi = 0.5, rc = 0.08, skin = 0.01;
  std::mt19937_64 rng(42);
  ParticleSet ps = random_particles(600, rng, L, ylo + 1e-6, yhi - 1e-6, 7);
  NeighborList nl(L, ylo, yhi, rc, skin);
  ps.permute(nl.cell_order(ps));
  nl.build(ps);
  expect_brute_force_rows(ps, nl, L, rc + skin);
  EXPECT_FALSE(nl.needs_rebuild(ps));
  // One fluid particle drifted by 0.6 skin (the others by 0: a velocity box [0, 0.6
  // skin] per unit time): no distance changed by more than that, the list still holds
  // every pair within rc (the test below); by 1.1 skin it may not.
  const std::size_t f = static_cast<std::size_t>(std::find(ps.phase.begin(), ps.phase.end(), Phase::fluid) - ps.phase.begin());
  const double xf = ps.x[f];
  ps.x[f] = std::fmod(xf + 0.6 * skin, L);
  nl.add_fluid_drift(1.0, 0.3 * skin, 0.0, 0.3 * skin);
  EXPECT_FALSE(nl.needs_rebuild(ps));
  nl.build(ps);
  ps.x[f] = std::fmod(ps.x[f] + 1.1 * skin, L);
  nl.add_fluid_drift(1.0, 0.55 * skin, 0.0, 0.55 * skin);
  EXPECT_TRUE(nl.needs_rebuild(ps));
  // All particles shifted alike by 3 skins (across the periodic end; the walls
  // measured, the fluid told): no pair changed.
  ps.x[f] = xf;
  ps.permute(nl.cell_order(ps));
  nl.build(ps);
  ParticleSet shifted = ps;
  for (auto& x : shifted.x) x = std::fmod(x + 3 * skin, L);
  nl.add_fluid_drift(1.0, 3 * skin, 0.0, 0.0);
  EXPECT_FALSE(nl.needs_rebuild(shifted));
  // The walls alone shifted (the fluid at rest): the walls' pairs changed by 3 skins.
  ParticleSet walls_moved = ps;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::wall) walls_moved.x[i] = std::fmod(ps.x[i] + 3 * skin, L);
  nl.build(ps);
  nl.add_fluid_drift(1.0, 0.0, 0.0, 0.0);
  EXPECT_TRUE(nl.needs_rebuild(walls_moved));

  // The same on a set not sorted by cell (the build keeps its own table of the
  // particles cell by cell then): the rows, and every particle in exactly one strip.
  std::mt19937_64 rng2(42);
  const ParticleSet raw = random_particles(600, rng2, L, ylo + 1e-6, yhi - 1e-6, 7);
  NeighborList unsorted(L, ylo, yhi, rc, skin);
  unsorted.build(raw);
  expect_brute_force_rows(raw, unsorted, L, rc + skin);
  std::vector<int> seen(raw.size(), 0);
  for (int st = 0; st < unsorted.strips(); ++st)
    for (std::uint32_t k = unsorted.strip_first(st); k < unsorted.strip_last(st); ++k) ++seen[unsorted.cell_item(k)];
  for (int c : seen) ASSERT_EQ(c, 1);
}

// The rebuild test is exact about what matters: whenever it says the list can be
// kept, every pair now within rc is in the list. Random displacements, some shared
// by all particles (a bulk flow), some only by the fluid (walls at rest), of sizes
// around the skin; the fluid's told as one drift (the box of its displacements per
// unit time), the walls' measured; checked by brute force each time.
TEST(NeighborList, KeptListHoldsEveryPairWithinTheSupport) {
  const double L = 1.0, ylo = -0.5, yhi = 0.5, rc = 0.08, skin = 0.02;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  ParticleSet ps = random_particles(400, rng, L, ylo + 0.1, yhi - 0.1, 5);
  NeighborList nl(L, ylo, yhi, rc, skin);
  ps.permute(nl.cell_order(ps));
  nl.build(ps);
  int kept = 0, rebuilt = 0;
  for (int trial = 0; trial < 60; ++trial) {
    ParticleSet moved = ps;
    const double bulk_x = 2 * skin * unit(rng), bulk_y = 0.5 * skin * unit(rng), own = 0.6 * skin * std::abs(unit(rng));
    const bool walls_rest = trial % 2 == 0;
    double x_lo = 1e9, x_hi = -1e9, y_lo = 1e9, y_hi = -1e9;
    for (std::size_t i = 0; i < moved.size(); ++i) {
      const bool still = walls_rest && moved.phase[i] == Phase::wall;
      const double dx = still ? 0 : bulk_x + own * unit(rng), dy = still ? 0 : bulk_y + own * unit(rng);
      moved.x[i] = std::fmod(moved.x[i] + dx + L, L);
      moved.y[i] += dy;
      if (moved.phase[i] == Phase::fluid) {
        x_lo = std::min(x_lo, dx);
        x_hi = std::max(x_hi, dx);
        y_lo = std::min(y_lo, dy);
        y_hi = std::max(y_hi, dy);
      }
    }
    nl.build(ps);  // a fresh start for each trial
    // centre: the box's; radius: the largest distance of a fluid displacement from it
    const double cx = 0.5 * (x_lo + x_hi), cy = 0.5 * (y_lo + y_hi);
    double r = 0;
    for (std::size_t i = 0; i < moved.size(); ++i)
      if (moved.phase[i] == Phase::fluid) {
        double dx = moved.x[i] - ps.x[i];
        dx -= L * std::round(dx / L);
        r = std::max(r, std::hypot(dx - cx, moved.y[i] - ps.y[i] - cy));
      }
    nl.add_fluid_drift(1.0, cx, cy, r);
    if (nl.needs_rebuild(moved)) {
      ++rebuilt;
      continue;
    }
    ++kept;
    for (std::size_t i = 0; i < moved.size(); ++i) {
      std::set<std::uint32_t> listed;
      for (auto k = nl.begin(i); k < nl.end(i); ++k) listed.insert(nl.neighbor(i, k));
      for (std::size_t j = 0; j < moved.size(); ++j) {
        if (i == j || (moved.phase[i] == Phase::wall && moved.phase[j] == Phase::wall)) continue;
        double dx = moved.x[i] - moved.x[j];
        dx -= L * std::round(dx / L);
        const double dy = moved.y[i] - moved.y[j];
        if (dx * dx + dy * dy < rc * rc) {
          ASSERT_TRUE(listed.count(static_cast<std::uint32_t>(j))) << "trial " << trial << ": pair " << i << ", " << j;
        }
      }
    }
  }
  // Both verdicts occur, so both branches were exercised.
  EXPECT_GT(kept, 5);
  EXPECT_GT(rebuilt, 5);
}


// The cell-by-cell skin test (NeighborList::add_cell_drift): in a shear flow the whole
// fluid's velocity spread would end the list after a few steps, while each pair of
// neighbouring cells has moved apart only by the shear across a cell or two. Kept for
// several times as many steps, the list must still hold every pair within the support
// at every step it is kept (walls at rest among the fluid: their cells bound them by
// the cell's own drift); a wall that moved turns the cell test off.
TEST(NeighborList, CellDriftsKeepAShearedListLongerAndItStillHoldsEveryPairWithinTheSupport) {
  const double L = 1.0, ylo = -0.5, yhi = 0.5, rc = 0.04, skin = 0.01;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  ParticleSet ps = random_particles(1600, rng, L, ylo + 0.02, yhi - 0.02, 10);
  // walls: a band at rest along the line where the shear flow below is at rest too
  for (std::size_t i = 0; i < ps.size(); ++i) ps.phase[i] = std::abs(ps.y[i]) < 0.015 ? Phase::wall : Phase::fluid;
  NeighborList nl(L, ylo, yhi, rc, skin);
  ps.permute(nl.cell_order(ps));
  nl.build(ps);
  ASSERT_TRUE(nl.sorted_for(ps));
  const std::size_t n = ps.size();
  const std::vector<char> listed = listed_pairs(nl, n);
  // Couette flow u = gamma y (1e-3 per step at the edges) with a little noise; dt = 1.
  const double gamma = 2e-3, noise = 2e-5;
  double R_whole = 0;
  int kept = 0, kept_by_whole = -1;
  for (int step = 0; step < 200; ++step) {
    std::vector<double> tx(n, 0.0), ty(n, 0.0);
    double x_lo = 1e9, x_hi = -1e9, y_lo = 1e9, y_hi = -1e9;
    for (std::size_t i = 0; i < n; ++i) {
      if (ps.phase[i] != Phase::fluid) continue;
      tx[i] = gamma * ps.y[i] + noise * unit(rng);
      ty[i] = noise * unit(rng);
      x_lo = std::min(x_lo, tx[i]);
      x_hi = std::max(x_hi, tx[i]);
      y_lo = std::min(y_lo, ty[i]);
      y_hi = std::max(y_hi, ty[i]);
    }
    const double cx = 0.5 * (x_lo + x_hi), cy = 0.5 * (y_lo + y_hi);
    double r = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (ps.phase[i] == Phase::fluid) r = std::max(r, std::hypot(tx[i] - cx, ty[i] - cy));
    report_cell_drifts(nl, ps, tx, ty);
    nl.add_fluid_drift(1.0, cx, cy, r);
    nl.end_cell_drifts();
    for (std::size_t i = 0; i < n; ++i) {
      if (ps.phase[i] != Phase::fluid) continue;  // walls at rest (exactly)
      ps.x[i] = std::fmod(ps.x[i] + tx[i] + L, L);
      ps.y[i] += ty[i];
    }
    R_whole += r;
    // The whole fluid's bound alone (walls at rest, so also |s| <= skin / 2 for them).
    if (kept_by_whole < 0 && (2 * R_whole > skin || std::hypot(cx, cy) * (step + 1) > 0.5 * skin)) kept_by_whole = step;
    if (nl.needs_rebuild(ps)) break;
    ++kept;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < i; ++j) {
        if (ps.phase[i] == Phase::wall && ps.phase[j] == Phase::wall) continue;
        double dx = ps.x[i] - ps.x[j];
        dx -= L * std::round(dx / L);
        const double dy = ps.y[i] - ps.y[j];
        if (dx * dx + dy * dy < rc * rc) {
          ASSERT_TRUE(listed[i * n + j]) << "step " << step << ": pair " << i << ", " << j << " missed";
        }
      }
  }
  std::printf("cell skin test: list kept %d steps (the whole fluid's bound alone: %d)\n", kept, kept_by_whole);
  ASSERT_GE(kept_by_whole, 1);
  // Cells two rows apart (w = 0.05, the threshold there still the skin: w = r_c + skin)
  // part by 2 gamma w = 2e-4 per step and spread by gamma w / 2 each, 3e-4 in all
  // (plus the noise) against the whole spread 1.9e-3: the list should last about six
  // times longer; at least three.
  EXPECT_GE(kept, 3 * kept_by_whole) << "kept " << kept << " steps; the whole fluid's bound " << kept_by_whole;
  EXPECT_LT(kept, 200) << "the shear should have forced a rebuild";

  // A wall that moved (a leaflet copy) leaves only the whole fluid's bound.
  ps.permute(nl.cell_order(ps));
  nl.build(ps);
  for (std::uint32_t c = 0; c < nl.cells(); ++c) nl.add_cell_drift(c, 1.0, 0.0, 0.0, 0.0);
  nl.add_fluid_drift(1.0, 0.0, 0.0, 0.6 * skin);  // past the whole bound, nothing moved per cell
  nl.end_cell_drifts();
  EXPECT_FALSE(nl.needs_rebuild(ps)) << "every cell at rest: no pair can have moved";
  for (std::size_t i = 0; i < n; ++i)
    if (ps.phase[i] == Phase::wall) {
      ps.y[i] += 1e-9;
      break;
    }
  EXPECT_TRUE(nl.needs_rebuild(ps)) << "a moved wall must leave the cell test off";
}

// The same test where it is tight: rows of cells sliding past each other (each cell row
// a plug flow of its own speed, which jumps from row to row), so that the cell bound is
// the rows' relative displacement itself. Over many starts the list must hold every
// pair within the support whenever it is kept (a bound without the cells' relative
// drift, or without their spreads, fails this).
TEST(NeighborList, CellDriftsNeverKeepAListPastAPairThatCameWithinTheSupport) {
  const double L = 0.5, ylo = -0.125, yhi = 0.125, rc = 0.04, skin = 0.01;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1, 1);
  int kept = 0, trials_kept = 0;
  for (int trial = 0; trial < 20; ++trial) {
    ParticleSet ps = random_particles(900, rng, L, ylo, yhi, 1);
    for (auto& phase : ps.phase) phase = Phase::fluid;
    NeighborList nl(L, ylo, yhi, rc, skin);
    ps.permute(nl.cell_order(ps));
    nl.build(ps);
    const std::size_t n = ps.size();
    const std::vector<char> listed = listed_pairs(nl, n);
    const double wy = (yhi - ylo) / 5;  // five cell rows of r_c + skin
    std::vector<double> row_u(5);
    for (double& u : row_u) u = 1e-3 * unit(rng);
    int kept_here = 0;
    for (int step = 0; step < 100; ++step) {
      std::vector<double> tx(n), ty(n);
      for (std::size_t i = 0; i < n; ++i) {
        const int row = std::clamp(static_cast<int>((ps.y[i] - ylo) / wy), 0, 4);
        tx[i] = row_u[static_cast<std::size_t>(row)] + 1e-5 * unit(rng);
        ty[i] = 1e-5 * unit(rng);
      }
      double x_lo = 1e9, x_hi = -1e9, y_lo = 1e9, y_hi = -1e9;
      for (std::size_t i = 0; i < n; ++i) {
        x_lo = std::min(x_lo, tx[i]);
        x_hi = std::max(x_hi, tx[i]);
        y_lo = std::min(y_lo, ty[i]);
        y_hi = std::max(y_hi, ty[i]);
      }
      report_cell_drifts(nl, ps, tx, ty);
      const double cx = 0.5 * (x_lo + x_hi), cy = 0.5 * (y_lo + y_hi);
      double r = 0;
      for (std::size_t i = 0; i < n; ++i) r = std::max(r, std::hypot(tx[i] - cx, ty[i] - cy));
      nl.add_fluid_drift(1.0, cx, cy, r);
      nl.end_cell_drifts();
      for (std::size_t i = 0; i < n; ++i) {
        ps.x[i] = std::fmod(ps.x[i] + tx[i] + L, L);
        ps.y[i] += ty[i];
      }
      if (nl.needs_rebuild(ps)) break;
      ++kept_here;
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < i; ++j) {
          double dx = ps.x[i] - ps.x[j];
          dx -= L * std::round(dx / L);
          const double dy = ps.y[i] - ps.y[j];
          if (dx * dx + dy * dy < rc * rc) {
            ASSERT_TRUE(listed[i * n + j]) << "trial " << trial << ", step " << step << ": pair " << i << ", " << j << " missed";
          }
        }
    }
    EXPECT_LT(kept_here, 100) << "trial " << trial << ": the sliding rows should have forced a rebuild";
    kept += kept_here;
    trials_kept += kept_here > 0;
  }
  EXPECT_GT(trials_kept, 10);  // the kept branch was exercised
  std::printf("sliding rows: lists kept %d steps over 20 starts\n", kept);
}

// The rows are written into per-thread regions sized from the previous build plus a
// margin (1/16 + 256 entries). A list that grows beyond that margin (here: the
// particles squeezed into a quarter of the height, four times the neighbours) makes
// the build start over with larger regions; a change of thread count counts afresh.
// Each build must still give exactly the brute-force rows, and the same rows for 1
// and 2 threads.
TEST(NeighborList, RowsStayExactWhenTheListOutgrowsItsRegionsOrTheThreadCountChanges) {
  const double L = 1.0, ylo = -0.5, yhi = 0.5, rc = 0.06, skin = 0.01;
  std::mt19937_64 rng(11);
  ParticleSet ps = random_particles(3000, rng, L, ylo + 1e-6, yhi - 1e-6, 9);
  NeighborList nl(L, ylo, yhi, rc, skin);
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(2);
  ps.permute(nl.cell_order(ps));
  nl.build(ps);
  expect_brute_force_rows(ps, nl, L, rc + skin);
  const std::size_t sparse = nl.pairs();
  for (auto& y : ps.y) y *= 0.25;  // four times the density
  ps.permute(nl.cell_order(ps));
  nl.build(ps);
  expect_brute_force_rows(ps, nl, L, rc + skin);
  EXPECT_GT(nl.pairs(), 3 * sparse);  // far beyond the margin: the restart was taken
  const std::vector<std::uint32_t> two = all_rows(nl, ps.size());
  omp_set_num_threads(1);
  nl.build(ps);
  expect_brute_force_rows(ps, nl, L, rc + skin);
  EXPECT_EQ(all_rows(nl, ps.size()), two) << "rows differ between 1 and 2 threads";
  omp_set_num_threads(threads_before);
}

TEST(NeighborList, CellOrderIsAPermutationSortedByCell) {
  ParticleSet ps;
  ps.resize(100);
  for (std::size_t i = 0; i < 100; ++i) {
    ps.x[i] = 0.99 - 0.0099 * static_cast<double>(i);
    ps.y[i] = 0.0;
  }
  NeighborList nl(1.0, -0.5, 0.5, 0.2, 0.0);
  auto order = nl.cell_order(ps);
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::uint32_t i = 0; i < 100; ++i) ASSERT_EQ(sorted[i], i);
  for (std::size_t i = 1; i < 100; ++i) EXPECT_LE(ps.x[order[i - 1]] - 0.2, ps.x[order[i]]);
}

// A leaflet is seen through the face nearest to the fluid particle: above / below
// the plate, beyond the tip, upstream of the root (leaflet_faces.hpp).
TEST(LeafletFaces, FluidSeesALeafletThroughItsNearestFace) {
  const dmhs::LeafletFrame f = dmhs::straight_leaflet_frame(0.01, 0.0, 1.0, 0.0, 0.005);  // root (10 mm, 0), along +x, 5 mm long
  const double period = 0.05;
  using dmhs::LeafletFace;
  EXPECT_EQ(dmhs::nearest_leaflet_face(f, 0.012, 0.001, period), LeafletFace::upper);
  EXPECT_EQ(dmhs::nearest_leaflet_face(f, 0.012, -0.001, period), LeafletFace::lower);
  EXPECT_EQ(dmhs::nearest_leaflet_face(f, 0.0151, 0.0, period), LeafletFace::tip);
  EXPECT_EQ(dmhs::nearest_leaflet_face(f, 0.0099, 0.0002, period), LeafletFace::root);
  // Periodic minimum image: a point just below x = 0 sees the same frame from the far side.
  const dmhs::LeafletFrame g = dmhs::straight_leaflet_frame(0.001, 0.0, 1.0, 0.0, 0.005);
  EXPECT_EQ(dmhs::nearest_leaflet_face(g, 0.0495, 0.0, period), LeafletFace::root);
  // A copy's face code selects exactly one of the four copies of a site.
  const std::vector<dmhs::LeafletFrame> frames = {f};
  int seen = 0;
  for (auto face : {LeafletFace::upper, LeafletFace::lower, LeafletFace::tip, LeafletFace::root})
    seen += dmhs::sees_leaflet_copy(frames, dmhs::leaflet_face_code(0, face), 0.013, -0.0004, period);
  EXPECT_EQ(seen, 1);
}

// The half sweep's rows (neighbor_list.hpp): every fluid-fluid pair is handled
// exactly once, by a particle whose row lists it in the first segment; walls sit in
// the second segment of every fluid row, the fluid that handles i in the third; and
// a handled neighbour lies in the handler's strip or the next one (periodic), which
// is what lets all even strips run at once. Strip count even (or 1), strips cover
// every particle once.
TEST(NeighborList, HalfSweepHandlesEveryFluidPairOnceWithinNeighbouringStrips) {
  for (double L : {1.0, 0.25}) {  // 12 strips; 3 columns -> one strip
    const double ylo = -0.5, yhi = 0.5, rc = 0.07, skin = 0.01;
    std::mt19937_64 rng(11);
    ParticleSet ps = random_particles(static_cast<std::size_t>(700 * L), rng, L, ylo + 1e-6, yhi - 1e-6, 6);
    NeighborList nl(L, ylo, yhi, rc, skin);
    ps.permute(nl.cell_order(ps));
    nl.build(ps);
    const int S = nl.strips();
    EXPECT_TRUE(S == 1 || (S >= 4 && S % 2 == 0)) << S;
    EXPECT_EQ(S == 1, L < 0.3) << S;
    std::vector<int> strip_of(ps.size(), -1);
    for (int s = 0; s < S; ++s)
      for (std::uint32_t k = nl.strip_first(s); k < nl.strip_last(s); ++k) {
        const std::uint32_t i = nl.cell_item(k);
        ASSERT_EQ(strip_of[i], -1) << "particle " << i << " in two strips";
        strip_of[i] = s;
      }
    for (int s : strip_of) ASSERT_GE(s, 0);
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> handled;
    long long fluid_pairs = 0;
    for (std::uint32_t i = 0; i < ps.size(); ++i) {
      auto nbr = [&](std::uint32_t k) { return nl.neighbor(i, k); };
      if (ps.phase[i] == Phase::wall) {
        ASSERT_EQ(nl.ahead_end(i), nl.begin(i));
        ASSERT_EQ(nl.wall_end(i), nl.begin(i));
        continue;
      }
      ASSERT_LE(nl.begin(i), nl.ahead_end(i));
      ASSERT_LE(nl.ahead_end(i), nl.wall_end(i));
      ASSERT_LE(nl.wall_end(i), nl.end(i));
      for (auto k = nl.begin(i); k < nl.ahead_end(i); ++k) {
        const std::uint32_t j = nbr(k);
        ASSERT_EQ(ps.phase[j], Phase::fluid);
        ++handled[{std::min(i, j), std::max(i, j)}];
        const int si = strip_of[i], sj = strip_of[j];
        ASSERT_TRUE(si == sj || sj == (si + 1) % S) << "handled pair " << i << ", " << j << " in strips " << si << ", " << sj;
      }
      for (auto k = nl.ahead_end(i); k < nl.wall_end(i); ++k) ASSERT_EQ(ps.phase[nbr(k)], Phase::wall);
      for (auto k = nl.wall_end(i); k < nl.end(i); ++k) {
        ASSERT_EQ(ps.phase[nbr(k)], Phase::fluid);
        ++fluid_pairs;  // each fluid pair is behind in exactly one of its two rows
      }
    }
    EXPECT_GT(fluid_pairs, 300);
    EXPECT_EQ(static_cast<long long>(handled.size()), fluid_pairs);
    for (const auto& [pair, times] : handled) ASSERT_EQ(times, 1) << pair.first << ", " << pair.second;
  }
}

// Half rows (NeighborList::set_full_rows(false), what a simulation uses unless a term
// sums whole neighbourhoods): every row's handled and wall segments are exactly those
// of the full list, the third segment is gone (end = wall_end for fluid), wall rows are
// unchanged, and the list holds the full list's entries less one per fluid pair.
TEST(NeighborList, HalfRowsKeepTheHandledAndWallSegmentsOnly) {
  const double L = 1.0, ylo = -0.5, yhi = 0.5, rc = 0.07, skin = 0.01;
  std::mt19937_64 rng(23);
  ParticleSet ps = random_particles(700, rng, L, ylo + 1e-6, yhi - 1e-6, 6);
  NeighborList full(L, ylo, yhi, rc, skin), half(L, ylo, yhi, rc, skin);
  ps.permute(full.cell_order(ps));
  full.build(ps);
  half.set_full_rows(false);
  half.build(ps);
  EXPECT_TRUE(full.full_rows());
  EXPECT_FALSE(half.full_rows());
  std::size_t behind = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    auto seg = [&](const NeighborList& nl, std::uint32_t a, std::uint32_t b) {
      std::vector<std::uint32_t> r;
      nl.for_each_entry(i, a, b, [&](std::uint32_t, std::uint32_t j) { r.push_back(j); });
      return r;
    };
    ASSERT_EQ(seg(half, half.begin(i), half.ahead_end(i)), seg(full, full.begin(i), full.ahead_end(i))) << i;
    ASSERT_EQ(seg(half, half.ahead_end(i), half.wall_end(i)), seg(full, full.ahead_end(i), full.wall_end(i))) << i;
    if (ps.phase[i] == Phase::fluid) {
      ASSERT_EQ(half.end(i), half.wall_end(i)) << i;
      behind += full.end(i) - full.wall_end(i);
    } else {
      ASSERT_EQ(seg(half, half.begin(i), half.end(i)), seg(full, full.begin(i), full.end(i))) << i;
    }
  }
  EXPECT_GT(behind, 300u);
  EXPECT_EQ(half.pairs() + behind, full.pairs());
}

// Entries in 2 bytes (neighbor_list.hpp): a set sorted by cell stores each entry as
// j - i reduced modulo n, and decodes to the same rows as the 32-bit form of an
// unsorted set -- across the periodic seam too, where j - i is about -n or +n before
// the reduction. Rows compared through the particles' ids.
TEST(NeighborList, CompactEntriesDecodeToTheSameRowsAsIndicesAcrossThePeriodicSeam) {
  const double L = 1.0, ylo = -0.5, yhi = 0.5, rc = 0.07, skin = 0.01;
  std::mt19937_64 rng(5);
  const ParticleSet unsorted = random_particles(2000, rng, L, ylo + 1e-6, yhi - 1e-6, 8);
  ParticleSet sorted = unsorted;
  NeighborList wide(L, ylo, yhi, rc, skin), compact(L, ylo, yhi, rc, skin);
  wide.build(unsorted);
  sorted.permute(compact.cell_order(sorted));
  compact.build(sorted);
  EXPECT_FALSE(wide.compact());
  EXPECT_TRUE(compact.compact());
  expect_brute_force_rows(sorted, compact, L, rc + skin);
  // The same neighbours by id, row by row (id i is at index i of the unsorted set).
  std::size_t seam = 0;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const auto id = static_cast<std::size_t>(sorted.id[i]);
    std::set<int> a, b;
    compact.for_each_entry(i, compact.begin(i), compact.end(i), [&](std::uint32_t, std::uint32_t j) {
      a.insert(sorted.id[j]);
      seam += std::abs(sorted.x[i] - sorted.x[j]) > 0.5 * L;
    });
    wide.for_each_entry(id, wide.begin(id), wide.end(id), [&](std::uint32_t, std::uint32_t j) { b.insert(unsorted.id[j]); });
    ASSERT_EQ(a, b) << "id " << id;
  }
  EXPECT_GT(seam, 100u) << "the test should list pairs across the periodic seam";
}

// NeighborList::fluid_ranges_in_box (the crossing monitor's candidates): after drifts
// reported as the integrator reports them -- a common velocity that carries the fluid
// across the periodic end and out below the grid, with a scatter of more than a cell
// about it -- every fluid particle inside a box (x modulo the period, boxes across the
// seam and beyond the grid included) lies in one of the ranges, and the ranges do not
// overlap.
TEST(NeighborList, FluidRangesInABoxHoldEveryFluidParticleNowInIt) {
  const double L = 1.0, ylo = -0.5, yhi = 0.5, rc = 0.07, skin = 0.01;
  std::mt19937_64 rng(9);
  ParticleSet ps = random_particles(2000, rng, L, -0.45, 0.45, 1);
  for (auto& p : ps.phase) p = Phase::fluid;
  NeighborList nl(L, ylo, yhi, rc, skin);
  ps.permute(nl.cell_order(ps));
  nl.build(ps);
  ASSERT_TRUE(nl.sorted_for(ps));
  std::uniform_real_distribution<double> unit(-1.0, 1.0), u01(0.0, 1.0);
  for (int drift = 0; drift < 10; ++drift) {
    const double cx = 0.37, cy = -0.06, spread = 0.012;  // per drift [m]
    for (std::size_t i = 0; i < ps.size(); ++i) {
      double ex, ey;
      do {
        ex = unit(rng);
        ey = unit(rng);
      } while (ex * ex + ey * ey > 1.0);
      ps.x[i] = std::fmod(ps.x[i] + cx + spread * ex + 2 * L, L);
      ps.y[i] += cy + spread * ey;
    }
    nl.add_fluid_drift(1.0, cx, cy, spread);
  }
  std::size_t found = 0, beyond_grid = 0;
  for (int b = 0; b < 400; ++b) {
    const double x0 = -0.5 + 2.0 * u01(rng), x1 = x0 + 0.3 * u01(rng);
    const double y0 = -1.3 + 2.0 * u01(rng), y1 = y0 + 0.3 * u01(rng);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> ranges;
    ASSERT_TRUE(nl.fluid_ranges_in_box(x0, x1, y0, y1, ranges));
    std::vector<int> in(ps.size(), 0);
    for (const auto& r : ranges)
      for (std::uint32_t i = r.first; i < r.second; ++i) ASSERT_EQ(in[i]++, 0) << "ranges overlap at " << i;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const double ux = ps.x[i] + L * std::ceil((x0 - ps.x[i]) / L);  // the first image at or after x0
      if (ux > x1 || ps.y[i] < y0 || ps.y[i] > y1) continue;
      ASSERT_EQ(in[i], 1) << "particle " << i << " at (" << ps.x[i] << ", " << ps.y[i] << ") in box [" << x0 << ", "
                          << x1 << "] x [" << y0 << ", " << y1 << "] is in no range";
      ++found;
      beyond_grid += ps.y[i] < ylo;
    }
  }
  EXPECT_GT(found, 1000u);
  EXPECT_GT(beyond_grid, 50u) << "the drift should carry particles below the grid";
}
