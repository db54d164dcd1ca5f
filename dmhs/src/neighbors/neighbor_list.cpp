#include "neighbors/neighbor_list.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <omp.h>
#include <utility>

namespace dmhs {

NeighborList::NeighborList(double length, double y_min, double y_max, double radius, double skin,
                           std::vector<LeafletFrame> leaflets)
    : grid_(length, y_min, y_max, radius + skin), search_radius_(radius + skin), skin_(skin),
      leaflets_() {
  set_leaflets(std::move(leaflets));
  // Strips of whole cell columns (cells are at least the search radius wide, so a
  // neighbour is at most one column away): S = ncx rounded down to even, the last
  // strip taking the odd column; one strip when fewer than 4 columns (then strip s + 1
  // and s - 1 would be the same strip).
  const int ncx = grid_.ncx, ncy = grid_.ncy;
  strips_ = ncx >= 4 ? ncx - ncx % 2 : 1;
  strip_cell_.resize(static_cast<std::size_t>(strips_) + 1);
  for (int s = 0; s < strips_; ++s) strip_cell_[static_cast<std::size_t>(s)] = static_cast<std::uint32_t>(s * ncy);
  strip_cell_[static_cast<std::size_t>(strips_)] = static_cast<std::uint32_t>(ncx * ncy);
}

void NeighborList::set_leaflets(std::vector<LeafletFrame> leaflets) {
  leaflets_ = std::move(leaflets);
  cut_through_ = std::any_of(leaflets_.begin(), leaflets_.end(), [](const LeafletFrame& f) { return f.cut_through; });
}

void NeighborList::cell_order(const ParticleSet& ps, std::uint32_t* order) const {
  // Counting sort; each particle's cell is computed twice (a few flops) instead of
  // being stored (4 bytes per particle at the moment of peak memory).
  const std::size_t n = ps.size();
  std::vector<std::uint32_t> count(grid_.cells() + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++count[column_major_cell(ps.x[i], ps.y[i]) + 1];
  std::partial_sum(count.begin(), count.end(), count.begin());
  for (std::size_t i = 0; i < n; ++i) order[count[column_major_cell(ps.x[i], ps.y[i])]++] = static_cast<std::uint32_t>(i);
  if (!windows_wanted_) return;
  // Fluid windows: within each column by y, ties in index order. The set comes sorted
  // this way from the last build, so an insertion sort moves little; a column far from
  // sorted (the first build) is given to a merge sort instead. Both are stable, so
  // the order is deterministic.
  const int ncx = grid_.ncx, ncy = grid_.ncy;
  const double* y = ps.y.data();
#pragma omp parallel for schedule(static)
  for (int cx = 0; cx < ncx; ++cx) {
    // count[c] is now the end of cell c (the start of c + 1)
    const std::size_t lo = cx == 0 ? 0 : count[static_cast<std::size_t>(cx * ncy - 1)];
    const std::size_t hi = count[static_cast<std::size_t>((cx + 1) * ncy - 1)];
    const std::size_t budget = 8 * (hi - lo);
    std::size_t moves = 0;
    for (std::size_t k = lo + 1; k < hi && moves <= budget; ++k) {
      const std::uint32_t item = order[k];
      const double yk = y[item];
      std::size_t m = k;
      while (m > lo && y[order[m - 1]] > yk) {
        order[m] = order[m - 1];
        --m;
      }
      order[m] = item;
      moves += k - m;
    }
    if (moves > budget)
      std::stable_sort(order + lo, order + hi, [y](std::uint32_t a, std::uint32_t b) { return y[a] < y[b]; });
  }
}

std::vector<std::uint32_t> NeighborList::cell_order(const ParticleSet& ps) const {
  std::vector<std::uint32_t> order(ps.size());
  cell_order(ps, order.data());
  return order;
}

std::uint32_t NeighborList::column_major_cell(double x, double y) const {
  return static_cast<std::uint32_t>(grid_.cx(x) * grid_.ncy + grid_.cy(y));
}

void NeighborList::build(const ParticleSet& ps) {
  const std::size_t n = ps.size();
  const std::uint32_t nc = grid_.cells();
  // Bin particles into cells (counting sort; cells computed twice rather than stored,
  // as in cell_order).
  cell_start_.assign(nc + 1, 0);
  cell_has_wall_.assign(nc, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = column_major_cell(ps.x[i], ps.y[i]);
    ++cell_start_[c + 1];
    if (ps.phase[i] == Phase::wall) cell_has_wall_[c] = 1;
  }
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  // A set sorted by cell (Simulation re-sorts before every build) is its own cell
  // order: no table of the particles cell by cell is kept then (cell_item(k) = k).
  sorted_ = true;
  for (std::uint32_t i = 0, previous = 0; i < n && sorted_; ++i) {
    const std::uint32_t c = column_major_cell(ps.x[i], ps.y[i]);
    sorted_ = c >= previous;
    previous = c;
  }
  if (sorted_) {
    std::vector<std::uint32_t>().swap(cell_items_);
  } else {
    cell_items_.resize(n);
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_items_[fill[column_major_cell(ps.x[i], ps.y[i])]++] = static_cast<std::uint32_t>(i);
  }
  // Compact entries (header) when every reduced difference j - i fits in 16 bits: in a
  // set sorted by cell a neighbour lies in i's column or the next one either side, so
  // |j - i| (mod n) is below the particles of the widest three neighbouring columns
  // (and never above n / 2).
  n_ = static_cast<std::int64_t>(n);
  {
    std::size_t widest = 0;
    const int cols = grid_.ncx, rows = grid_.ncy;
    auto column = [&](int cx) {
      cx = ((cx % cols) + cols) % cols;
      return static_cast<std::size_t>(cell_start_[static_cast<std::size_t>((cx + 1) * rows)] -
                                      cell_start_[static_cast<std::size_t>(cx * rows)]);
    };
    for (int cx = 0; cx < cols; ++cx)
      widest = std::max(widest, cols >= 3 ? column(cx - 1) + column(cx) + column(cx + 1) : n);
    compact_ = sorted_ && std::min(widest, n / 2 + 1) <= 32767;
  }
  // With a leaflet cutting fluid pairs the windows are made only for consumers that all
  // sweep them: the particles with a cut pair then keep their handled pairs in the rows
  // (CUT PAIRS in the header), which no rows-only consumer could tell apart.
  windows_ = windows_wanted_ && sorted_ && strips_ > 1 && (!cut_through_ || windows_only_) && build_windows(ps);
  if (!windows_) std::vector<std::uint32_t>().swap(windows_of_);
  // With windows for every consumer of the fluid pairs, the fluid rows keep only their walls.
  const bool fluid_in_rows = !(windows_ && windows_only_);
  fluid_in_rows_ = fluid_in_rows;
  // ... and the handled fluid pairs of the particles with a cut pair.
  const bool cut_rows = windows_ && cut_through_;
  const double r2max = search_radius_ * search_radius_;
  const double L = grid_.length, halfL = 0.5 * L;
  const int ncx = grid_.ncx, ncy = grid_.ncy;
  // False if no candidate of fluid particle i at (xi, yi) can cross a cutting
  // leaflet's centre line (i is farther than r_s from every such line).
  const double cut_reach = search_radius_ * (1.0 + 1e-9);
  auto may_reach_cut_line = [&](double xi, double yi) {
    for (const LeafletFrame& f : leaflets_)
      if (f.cut_through && may_reach_centre_line(f, xi, yi, cut_reach, L)) return true;
    return false;
  };
  // True if the segment from particle i at (xi, yi) to the neighbour at r_i - (dx, dy)
  // crosses a cutting leaflet's centre line.
  auto cut_by_leaflet = [&](double xi, double yi, double dx, double dy) {
    for (const LeafletFrame& f : leaflets_)
      if (f.cut_through && crosses_centre_line(f, xi, yi, xi - dx, yi - dy, L)) return true;
    return false;
  };

  // The face of leaflet k nearest to fluid particle j (a scan of the leaflet's centre
  // line), for the fluid-copy pairs: found once per build for each fluid particle next
  // to a leaflet instead of once for each of its ~20 copy neighbours, from both rows.
  // (Threads that meet the same particle store the same value: relaxed atomics.)
  const std::size_t frames = leaflets_.size();
  face_memo_.assign(frames > 0 ? n * frames : 0, std::int8_t{-1});
  auto sees_copy = [&](double code, std::uint32_t j) {
    const int c = static_cast<int>(code) - 1;
    const std::size_t k = static_cast<std::size_t>(c / 4);
    std::atomic_ref<std::int8_t> memo(face_memo_[j * frames + k]);
    std::int8_t face = memo.load(std::memory_order_relaxed);
    if (face < 0) {
      face = static_cast<std::int8_t>(nearest_leaflet_face(leaflets_[k], ps.x[j], ps.y[j], grid_.length));
      memo.store(face, std::memory_order_relaxed);
    }
    return face == c % 4;
  };

  // The cells whose fluid can have a cut pair: a pair closer than the search radius r_s
  // that crosses a centre line has both ends within r_s (in x and in y) of the line's
  // bounding box, so a cell whose box, widened by r_s, misses every cutting frame's box
  // (x periodic; the edge rows reach out, as the grid clamps particles beyond it into
  // them) has none. Its fluid visits only cells with walls: the cells without would be
  // read for the cut test alone (its handled fluid goes into the row only with a cut
  // pair), most of a valve's build.
  if (cut_rows) {
    const double wx = 1.0 / grid_.inv_wx, wy = 1.0 / grid_.inv_wy;
    const double grow = search_radius_ * (1.0 + 1e-9) + 1e-6 * std::max(wx, wy);
    near_cut_.assign(grid_.cells(), 0);
    for (const LeafletFrame& f : leaflets_) {
      if (!f.cut_through) continue;
      const auto [bx0, bx1, by0, by1] = centre_line_box(f);
      for (int cx = 0; cx < ncx; ++cx)
        for (int cy = 0; cy < ncy; ++cy) {
          const double y0 = cy == 0 ? -std::numeric_limits<double>::infinity() : grid_.y_min + cy * wy;
          const double y1 = cy == ncy - 1 ? std::numeric_limits<double>::infinity() : grid_.y_min + (cy + 1) * wy;
          if (y1 + grow < by0 || y0 - grow > by1) continue;
          for (int k = -1; k <= 1; ++k) {
            const double x0 = cx * wx + k * L, x1 = (cx + 1) * wx + k * L;
            if (x1 + grow >= bx0 && x0 - grow <= bx1) near_cut_[static_cast<std::size_t>(cx * ncy + cy)] = 1;
          }
        }
    }
  }

  // Handler of a fluid-fluid pair (strip_sweep.hpp): the lower index within a strip,
  // else the particle whose strip is the other's left neighbour. i in strip si, j in
  // strip sj (the strip of j's cell, found once per cell by visit below).
  const int S = strips_;
  auto strip = [&](std::size_t k) { return std::min(grid_.cx(ps.x[k]), S - 1); };
  auto handles = [S](std::size_t i, int si, std::uint32_t j, int sj) {
    if (si == sj) return j > i;
    return sj == (si + 1) % S;
  };

  // Visit the 3x3 block of cells around particle i, x periodic; call f(j, sj) for each
  // candidate j within the search radius, sj the strip of j's cell. A fluid particle's
  // half row (full_rows_ off) keeps only the fluid it handles and its walls: a cell
  // without walls none of whose particles i handles is skipped unread -- one of a lower
  // index range in i's strip (the set sorted by cell), or one in a strip other than
  // i's and the next (about half of the 3x3 block; the rows come out the same, entry
  // for entry).
  // cut is set when a fluid pair of i's was cut (fluid i only).
  auto visit = [&](std::size_t i, auto&& f, bool& cut) __attribute__((always_inline)) {
    const int cxi = grid_.cx(ps.x[i]), cyi = grid_.cy(ps.y[i]);
    const bool wall_i = ps.phase[i] == Phase::wall;
    const bool half_row = !wall_i && !full_rows_;
    const int si = half_row ? strip(i) : 0;
    const double face_i = ps.face(i);
    const int nx = ncx >= 3 ? 3 : ncx;
    // A fluid particle farther than r_s from every cutting centre line has no cut pair
    // (may_reach_centre_line): its candidates skip the cut test, and with windows it
    // reads no fluid-only cell. The two bounds are both conservative and neither holds
    // the other (the chord widened by the band against the line's bounding box, cell
    // by cell), so the fluid-only cells are read only where both allow a cut pair.
    const bool may_cut = cut_through_ && !wall_i && may_reach_cut_line(ps.x[i], ps.y[i]);
    const bool cut_possible = cut_rows && may_cut && near_cut_[static_cast<std::size_t>(cxi * ncy + cyi)];
    for (int oy = -1; oy <= 1; ++oy) {
      const int cyj = cyi + oy;
      if (cyj < 0 || cyj >= ncy) continue;
      for (int k = 0; k < nx; ++k) {
        const int ox = ncx >= 3 ? k - 1 : k - cxi;
        const int cxj = ((cxi + ox) % ncx + ncx) % ncx;
        const std::uint32_t c = static_cast<std::uint32_t>(cxj * ncy + cyj);
        const int sj = std::min(cxj, S - 1);
        if (half_row && !cell_has_wall_[c]) {
          if (!fluid_in_rows && !cut_possible) continue;
          if (sj == si ? sorted_ && cell_start_[c + 1] <= i + 1 : sj != (si + 1) % S) continue;
        }
        for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
          const std::uint32_t j = cell_item(s);
          if (j == i) continue;
          if (wall_i && ps.phase[j] == Phase::wall) continue;
          double dx = ps.x[i] - ps.x[j];
          if (dx > halfL) dx -= L;
          else if (dx < -halfL) dx += L;
          const double dy = ps.y[i] - ps.y[j];
          if (dx * dx + dy * dy >= r2max) continue;
          // A leaflet copy sees only the fluid nearest to its face.
          if (wall_i && face_i != 0.0 && !sees_copy(face_i, j)) continue;
          if (!wall_i && ps.wall_slot[j] >= 0) {
            const double face_j = ps.face(j);
            if (face_j != 0.0 && !sees_copy(face_j, static_cast<std::uint32_t>(i))) continue;
          }
          // Fluid on the two sides of a thin flexible leaflet do not see each other.
          if (may_cut && ps.phase[j] == Phase::fluid && cut_by_leaflet(ps.x[i], ps.y[i], dx, dy)) {
            cut = true;
            continue;
          }
          f(j, sj);
        }
      }
    }
  };

  // One pass over the candidates, written straight into the compressed rows. Each
  // thread lists a contiguous block of particles (the blocks of a static schedule)
  // into its own region of nbr_: region t starts at R_t = sum_{s<t} (N_s + N_s/16 +
  // 256), N_s the entries of block s in the previous build (counted in a first pass at
  // the first build or when the thread count changes). Afterwards the blocks are
  // closed up in block order: block t moves left to the sum of the actual sizes before
  // it, which is at most R_t, so a serial memmove in that order never overwrites rows
  // not yet moved. A block that outgrows its region (the list grew by more than the
  // margin since the last build) makes the build start over with regions sized from
  // the sizes just measured. The list is the same for any thread count, and no copy of
  // it is kept beside it: its memory is the list plus the margin.
  // Each row is written in its three segments (header): the candidates are visited
  // once, the fluid neighbours i handles go straight into the row, the walls and the
  // fluid that handles i into two small buffers appended behind them.
  // Per row: the number of listed neighbours, of handled fluid neighbours and of
  // walls; turned into offsets below.
  offsets_.resize(n + 1);  // row i's entry count in offsets_[i + 1] until the prefix sum below
  ahead_len_.resize(n);
  wall_len_.resize(n);
  bool row_too_long = false;
  bool overflow = false, count_first = false;
#pragma omp parallel
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num()), nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t a = n * t / nt, b = n * (t + 1) / nt;
#pragma omp single
    {
      count_first = block_size_.size() != nt;
      if (count_first) block_size_.assign(nt, 0);
    }
    if (count_first) {
      std::size_t c = 0;
      // Exactly the entries the rows will hold (a half row leaves out the fluid that
      // handles i): regions sized for whole rows would leave the pages between one
      // block's rows and the next block's region touched, half a list per thread.
      for (std::size_t i = a; i < b; ++i) {
        const bool fluid_i = ps.phase[i] == Phase::fluid;
        const int si = strip(i);
        bool cut = false;
        std::size_t handled = 0;
        visit(
            i,
            [&](std::uint32_t j, int sj) {
              if (!fluid_i || full_rows_ || ps.phase[j] != Phase::fluid) ++c;
              else if (handles(i, si, j, sj)) ++handled;
            },
            cut);
        if (fluid_in_rows || (cut_rows && cut)) c += handled;
      }
      block_size_[t] = c;
    }
    std::vector<std::uint32_t> walls, behind, ahead;
    for (;;) {
#pragma omp barrier
#pragma omp single
      {
        region_begin_.assign(nt + 1, 0);
        for (std::size_t s = 0; s < nt; ++s)
          region_begin_[s + 1] = region_begin_[s] + block_size_[s] + block_size_[s] / 16 + 256;
        const bool have = compact_ ? bool(nbr16_) : bool(nbr_);
        if (!have || nbr_size_ < region_begin_[nt]) {
          nbr_.reset();  // free first: the old rows are not needed
          nbr16_.reset();
          nbr_size_ = region_begin_[nt];
          // default-initialised: pages untouched until written
          if (compact_) nbr16_.reset(new std::int16_t[nbr_size_]);
          else nbr_.reset(new std::uint32_t[nbr_size_]);
        }
        overflow = false;
      }
      std::uint32_t* out = nbr_.get();
      std::int16_t* out16 = nbr16_.get();
      const std::size_t lim = region_begin_[t + 1];
      std::size_t pos = region_begin_[t];
      const std::int64_t nn = n_, half_n = n_ / 2;
      std::size_t i_row = 0;  // the row being written (put's i)
      auto put = [&](std::uint32_t j) {
        if (pos < lim) {
          if (out16) {
            // j - i reduced to (-n/2, n/2] (decode adds it back modulo n); |d| <= 32767
            // (the bound above)
            std::int64_t d = static_cast<std::int64_t>(j) - static_cast<std::int64_t>(i_row);
            if (d > half_n) d -= nn;
            else if (d < -half_n) d += nn;
            out16[pos] = static_cast<std::int16_t>(d);
          } else {
            out[pos] = j;
          }
        }
        ++pos;
      };
      for (std::size_t i = a; i < b; ++i) {
        const std::size_t before = pos;
        i_row = i;
        if (ps.phase[i] == Phase::fluid) {
          walls.clear();
          behind.clear();
          ahead.clear();
          const int si = strip(i);
          bool cut = false;
          visit(
              i,
              [&](std::uint32_t j, int sj) {
                if (ps.phase[j] != Phase::fluid) walls.push_back(j);
                else if (handles(i, si, j, sj)) {
                  if (fluid_in_rows) put(j);
                  else if (cut_rows) ahead.push_back(j);
                } else if (full_rows_) behind.push_back(j);
              },
              cut);
          if (cut_rows && cut) {
            // i had a cut pair: its handled pairs in the row, its windows empty.
            for (const std::uint32_t j : ahead) put(j);
            windows_of_[3 * i] = static_cast<std::uint32_t>(i + 1);
            windows_of_[3 * i + 1] = windows_of_[3 * i + 2] = 0;
          }
          if (pos - before > kMaxSegment || walls.size() > kMaxSegment) {
#pragma omp atomic write
            row_too_long = true;
          }
          ahead_len_[i] = static_cast<std::uint16_t>(pos - before);
          wall_len_[i] = static_cast<std::uint16_t>(walls.size());
          for (const std::uint32_t j : walls) put(j);
          for (const std::uint32_t j : behind) put(j);
        } else {
          bool cut = false;
          visit(i, [&](std::uint32_t j, int) { put(j); }, cut);
          ahead_len_[i] = wall_len_[i] = 0;
        }
        offsets_[i + 1] = static_cast<std::uint32_t>(pos - before);
      }
      block_size_[t] = pos - region_begin_[t];
      if (pos > lim) {
#pragma omp atomic write
        overflow = true;
      }
#pragma omp barrier
      bool again;
#pragma omp atomic read
      again = overflow;
      if (!again) break;
    }
#pragma omp single
    {
      offsets_[0] = 0;
      for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
      // Close up the regions (block 0 is in place).
      std::size_t to = block_size_[0];
      for (std::size_t s = 1; s < nt; ++s) {
        if (compact_) std::memmove(nbr16_.get() + to, nbr16_.get() + region_begin_[s], block_size_[s] * sizeof(std::int16_t));
        else std::memmove(nbr_.get() + to, nbr_.get() + region_begin_[s], block_size_[s] * sizeof(std::uint32_t));
        to += block_size_[s];
      }
    }
  }
  if (row_too_long)
    throw std::runtime_error(fmt::format("a neighbour row segment holds more than {} particles (the support spans "
                                         "hundreds of spacings): numerics.support_factor is far too large",
                                         kMaxSegment));
  // The skin test's start (needs_rebuild): the walls' positions, no fluid drift yet.
  walls_.clear();
  wall_x0_.clear();
  wall_y0_.clear();
  double extent = 0;
  for (std::size_t i = 0; i < n; ++i) {
    extent = std::max({extent, std::abs(ps.x[i]), std::abs(ps.y[i])});
    if (ps.phase[i] != Phase::wall) continue;
    walls_.push_back(static_cast<std::uint32_t>(i));
    wall_x0_.push_back(ps.x[i]);
    wall_y0_.push_back(ps.y[i]);
  }
  drift_sx_ = drift_sy_ = drift_r_ = 0;
  cell_sx_.assign(nc, 0.0);
  cell_sy_.assign(nc, 0.0);
  cell_r_.assign(nc, 0.0);
  fluid_drifts_ = cell_drifts_ = 0;
  rounding_ = std::ldexp(std::max(extent, grid_.length), -52);
  built_ = true;
  ++builds_;
}

bool NeighborList::build_windows(const ParticleSet& ps) {
  const int ncx = grid_.ncx, ncy = grid_.ncy;
  const double* y = ps.y.data();
  const double rs = search_radius_ * (1.0 + 1e-12);  // (the margin covers y +- r_s's rounding)
  auto column_begin = [&](int cx) { return cell_start_[static_cast<std::size_t>(cx * ncy)]; };
  bool by_y = true;
#pragma omp parallel for schedule(static) reduction(&& : by_y)
  for (int cx = 0; cx < ncx; ++cx)
    for (std::uint32_t k = column_begin(cx) + 1; k < column_begin(cx + 1); ++k) by_y = by_y && !(y[k] < y[k - 1]);
  if (!by_y) return false;
  windows_of_.resize(3 * ps.size());
  const double* x = ps.x.data();
  const double L = grid_.length, half_L = 0.5 * L, rs2 = rs * rs;
  // Farther than r_s from i (periodic along x): outside every pair until the next build.
  auto beyond = [&](std::uint32_t i, std::uint32_t j) {
    double dx = x[i] - x[j];
    if (dx > half_L) dx -= L;
    else if (dx < -half_L) dx += L;
    const double dy = y[i] - y[j];
    return dx * dx + dy * dy > rs2;
  };
  // Per column, three pointers that only move up as y_i does: the end of i's own
  // column's window and the two ends of the next column's (bounds inclusive: a particle
  // exactly r_s away in y is in, which costs nothing and keeps the rounding of r_s out).
  // Each window is then trimmed at its ends to the first and last particle within r_s
  // of i in the plane: a window's ends hold the particles near +-r_s in y, which are
  // within r_s only straight above or below i, and a particle far from the next column
  // reaches only its middle. The pairs are the same; the octets per fluid particle fall
  // from 3.0 to 2.33 on the benchmark channel (bench counters), from 4.2 to 2.7 on a
  // jittered lattice, most of those that go holding no pair.
#pragma omp parallel for schedule(static)
  for (int cx = 0; cx < ncx; ++cx) {
    const std::uint32_t first = column_begin(cx), last = column_begin(cx + 1);
    const int nx = (cx + 1) % ncx;
    const std::uint32_t next_first = column_begin(nx), next_last = column_begin(nx + 1);
    std::uint32_t a = first, b0 = next_first, b1 = next_first;
    for (std::uint32_t i = first; i < last; ++i) {
      const double lo = y[i] - rs, hi = y[i] + rs;
      a = std::max(a, i + 1);
      while (a < last && !(y[a] > hi)) ++a;
      while (b0 < next_last && y[b0] < lo) ++b0;
      b1 = std::max(b1, b0);
      while (b1 < next_last && !(y[b1] > hi)) ++b1;
      std::uint32_t same_end = a, next_begin = b0, next_end = b1;
      while (same_end > i + 1 && beyond(i, same_end - 1)) --same_end;
      while (next_begin < next_end && beyond(i, next_begin)) ++next_begin;
      while (next_end > next_begin && beyond(i, next_end - 1)) --next_end;
      windows_of_[3 * std::size_t{i}] = same_end;
      windows_of_[3 * std::size_t{i} + 1] = next_begin;
      windows_of_[3 * std::size_t{i} + 2] = next_end;
    }
  }
  return true;
}

void NeighborList::add_fluid_drift(double dt, double cx, double cy, double radius) {
  // (A non-finite velocity makes s and R NaN: no rebuild is asked for -- none could be
  // built -- and the stability guard stops the run.)
  ++fluid_drifts_;
  drift_sx_ += dt * cx;
  drift_sy_ += dt * cy;
  // Each drifted coordinate is rounded once (and once more at the periodic wrap): 2 ulps
  // of the largest position per axis.
  drift_r_ += std::abs(dt) * radius + 2.0 * std::sqrt(2.0) * rounding_;
}

bool NeighborList::fluid_ranges_in_box(double x0, double x1, double y0, double y1,
                                       std::vector<std::pair<std::uint32_t, std::uint32_t>>& out) const {
  // A particle now at x = X + d with |d - s| <= R was at X in [x0 - s_x - R, x1 - s_x + R]
  // (and the same in y) at the build; a margin of a millionth of a cell covers the
  // rounding of these bounds.
  const double wx = 1.0 / grid_.inv_wx, wy = 1.0 / grid_.inv_wy;
  const double grow = drift_r_ + 1e-6 * std::max(wx, wy);
  const double bx0 = x0 - drift_sx_ - grow, bx1 = x1 - drift_sx_ + grow;
  const double by0 = y0 - drift_sy_ - grow, by1 = y1 - drift_sy_ + grow;
  if (!std::isfinite(bx0) || !std::isfinite(bx1) || !std::isfinite(by0) || !std::isfinite(by1)) return false;
  const int ncx = grid_.ncx, ncy = grid_.ncy;
  // Columns: the cells' x ranges [c wx, (c + 1) wx) modulo ncx; all of them once the box
  // spans the period.
  const double first_col = std::floor(bx0 * grid_.inv_wx), last_col = std::floor(bx1 * grid_.inv_wx);
  const int columns = last_col - first_col + 1 >= ncx ? ncx : static_cast<int>(last_col - first_col) + 1;
  const int c0 = columns == ncx ? 0 : static_cast<int>(first_col - ncx * std::floor(first_col / ncx));
  // Rows: clamped as the build clamped the particles beyond the grid into its edge cells.
  const int r0 = grid_.cy(by0), r1 = grid_.cy(by1);
  for (int k = 0; k < columns; ++k) {
    const int c = (c0 + k) % ncx;
    const std::size_t base = static_cast<std::size_t>(c) * static_cast<std::size_t>(ncy);
    const std::uint32_t first = cell_start_[base + static_cast<std::size_t>(r0)];
    const std::uint32_t last = cell_start_[base + static_cast<std::size_t>(r1) + 1];
    if (first < last) out.emplace_back(first, last);
  }
  return true;
}

void fluid_rows_misuse(const char* who) {
  std::fprintf(stderr, "dmhs: internal error: %s sweeps the fluid pairs of neighbour rows built without them "
                       "(NeighborList::set_fluid_windows)\n", who);
  std::abort();
}

void half_row_misuse(std::size_t i) {
  std::fprintf(stderr, "dmhs: internal error: whole-neighbourhood visit of fluid particle %zu on a neighbour list "
                       "with half rows (NeighborList::set_full_rows)\n", i);
  std::abort();
}

bool NeighborList::needs_rebuild(const ParticleSet& ps) const {
  // A listed pair stays valid while its distance has changed by less than the skin.
  // With d_k the displacement of particle k since the build and any common shift s,
  //   | |r_ij| - |r_ij^0| | <= |d_i - d_j| = |(d_i - s) - (d_j - s)| <= 2 max_k |d_k - s|,
  // so the list is rebuilt once 2 max_k |d_k - s| may exceed the skin. The fluid moves
  // only by the integrator's drifts, dt t_k per step (add_fluid_drift): with a centre
  // c and a radius h of a drift's velocities, |t_k - c| <= h, so for s = sum dt c
  // every fluid displacement has |d_k - s| <= R = sum dt h -- an exact
  // bound without a stored position per particle (8 bytes each in single precision
  // before). A flow that moves one way (walls at rest, the bulk flowing) gets the
  // small R of its velocity spread, not of its speed. The walls (leaflet copies move
  // with their beads) are measured against the same s from their positions at the
  // build.
  if (!built_) return true;
  const double reach = 0.5 * skin_;
  bool whole_ok = !(drift_r_ > reach);
  const double lim2 = reach * reach;
  const double L = grid_.length, halfL = 0.5 * L;
  double wall_dev2 = 0;  // max_w |d_w - s|^2
  bool walls_moved = false, walls_lost = false;
  const std::size_t n = ps.size(), walls = walls_.size();
#pragma omp parallel for schedule(static) reduction(max : wall_dev2) reduction(|| : walls_moved, walls_lost) \
    reduction(&& : whole_ok)
  for (std::size_t w = 0; w < walls; ++w) {
    const std::uint32_t i = walls_[w];
    if (i >= n) {
      walls_lost = true;
      continue;
    }
    double dx = ps.x[i] - wall_x0_[w];
    if (dx > halfL) dx -= L;
    else if (dx < -halfL) dx += L;
    double dy = ps.y[i] - wall_y0_[w];
    walls_moved = walls_moved || dx != 0 || dy != 0;
    dx -= drift_sx_;
    dy -= drift_sy_;
    const double dev2 = dx * dx + dy * dy;
    if (dev2 > lim2) whole_ok = false;
    wall_dev2 = std::max(wall_dev2, dev2);
  }
  if (walls_lost) return true;
  if (whole_ok) return false;
  // The whole fluid's bound has run out. With every drift also reported cell by cell
  // (a sorted set, walls at rest, at least five cell columns so that no two offsets
  // below reach the same cell) each pair is bounded by its own two cells instead.
  const bool by_cells = sorted_ && grid_.ncx >= 5 && fluid_drifts_ > 0 && cell_drifts_ == fluid_drifts_ && !walls_moved;
  if (!by_cells) return true;
  // Every pair's displacement difference is at most G (fluid-fluid 2R, fluid-wall
  // R + |d_w - s|): the cells need to show only what G cannot.
  const double G = std::max(2.0 * drift_r_, drift_r_ + std::sqrt(wall_dev2));
  return cells_need_rebuild(G);
}

bool NeighborList::cells_need_rebuild(double G) const {
  // Particles p of cell a and q of cell b (cells of the build): with S_a, R_a the sums
  // of a's drifts (add_cell_drift), |d_p - S_a| <= R_a for its fluid and |d_w - S_a| =
  // |S_a| for a wall at rest, so with Q_a = max(R_a, |S_a| if a holds a wall)
  //   |d_p - d_q| <= Q_a + |S_a - S_b| + Q_b.
  // A pair that was not listed was more than the search radius r_s = r_c + skin apart,
  // and at least D_ab, the distance between the two cells' boxes; it can be within the
  // support r_c now only if |d_p - d_q| > T_ab = max(r_s, D_ab) - r_c. Cells more than
  // two columns or rows apart have D_ab >= 2 w_min; G covers them where G <= T there.
  const int ncx = grid_.ncx, ncy = grid_.ncy;
  const double wx = 1.0 / grid_.inv_wx, wy = 1.0 / grid_.inv_wy, rs = search_radius_, rc = search_radius_ - skin_;
  auto threshold = [&](int ox, int oy) {
    const double D = std::hypot(std::max(0, std::abs(ox) - 1) * wx, std::max(0, std::abs(oy) - 1) * wy);
    return std::max(rs, D) - rc;
  };
  if (G > std::max(rs, 2.0 * std::min(wx, wy)) - rc) return true;
  // The offsets (ox, oy) of a 5 x 5 block, each unordered pair of cells once, and the
  // cell itself; only those whose threshold G does not already meet.
  struct Offset {
    int ox, oy;
    double T;
  };
  Offset offsets[13];
  int m = 0;
  for (int ox = 0; ox <= 2; ++ox)
    for (int oy = -2; oy <= 2; ++oy) {
      if (ox == 0 && oy < 0) continue;
      const double T = threshold(ox, oy);
      if (G > T) offsets[m++] = {ox, oy, T};
    }
  const std::uint32_t nc = grid_.cells();
  // (Distances as sqrt of the squares, not hypot: this runs for every cell pair at
  // every step once the whole bound is out; the relative margins cover the rounding,
  // always towards a rebuild.)
  auto Q = [&](std::uint32_t c) {
    if (!cell_has_wall_[c]) return cell_r_[c];
    const double S = std::sqrt(cell_sx_[c] * cell_sx_[c] + cell_sy_[c] * cell_sy_[c]) * (1.0 + 1e-12);
    return std::max(cell_r_[c], S);
  };
  bool rebuild = false;
#pragma omp parallel for schedule(static) reduction(|| : rebuild)
  for (std::uint32_t a = 0; a < nc; ++a) {
    if (cell_start_[a] == cell_start_[a + 1]) continue;  // an empty cell has no pairs
    const int ax = static_cast<int>(a) / ncy, ay = static_cast<int>(a) % ncy;
    const double Qa = Q(a);
    for (int k = 0; k < m; ++k) {
      const int by = ay + offsets[k].oy;
      if (by < 0 || by >= ncy) continue;
      int bx = ax + offsets[k].ox;
      if (bx >= ncx) bx -= ncx;
      const std::uint32_t b = static_cast<std::uint32_t>(bx * ncy + by);
      if (cell_start_[b] == cell_start_[b + 1]) continue;
      // Q_a + Q_b + |S_a - S_b| > T, compared as |S_a - S_b|^2 > (T - Q_a - Q_b)^2
      const double room = offsets[k].T - Qa - Q(b);
      const double ex = cell_sx_[a] - cell_sx_[b], ey = cell_sy_[a] - cell_sy_[b];
      if (room < 0 || (ex * ex + ey * ey) * (1.0 + 1e-12) > room * room) rebuild = true;
    }
  }
  return rebuild;
}

}  // namespace dmhs
