#pragma once
// Verlet neighbour list in compressed-row form, built from a periodic cell grid,
// with a skin so it can be reused for many steps. Fluid particles list their fluid
// and wall neighbours (with full rows every fluid neighbour, with half rows each
// fluid pair once, below); wall particles list only fluid neighbours (all the wall
// condition needs), so a wall particle accumulates only its own sums. A leaflet copy and a fluid particle are
// neighbours only if the copy's face is the one nearest to the fluid particle
// (neighbors/leaflet_faces.hpp); two fluid particles on opposite sides of a flexible
// leaflet's centre line are not neighbours (frames with cut_through).
//
// Newton's third law without races (the half sweep of the hot pair terms,
// neighbors/strip_sweep.hpp): the cell columns are grouped into S strips, S even
// (S = ncx, or ncx - 1 with the last strip two columns wide; S = 1 when the box is
// fewer than 4 cells long), each strip one column or more wide, so that every
// neighbour of a particle lies in its own strip or the next one either side
// (periodic). Each fluid-fluid pair is given to one of its two particles, its
// handler: the lower index within a strip, else the particle whose strip is the
// other's left neighbour (strip s handles its pairs with strip s + 1 mod S). A
// fluid particle's row is kept in three segments,
//   [begin, ahead_end)     fluid neighbours it handles,
//   [ahead_end, wall_end)  wall neighbours (always handled from the fluid side),
//   [wall_end, end)        fluid neighbours that handle it,
// so a term that visits [begin, wall_end) and writes to both particles of each pair
// touches only particles of strips s and s + 1: all even strips can run at once, then
// all odd ones, and every sum is accumulated in the same order for any thread count.
// The third segment is needed only by a consumer that sums over a fluid particle's
// whole neighbourhood from its own side (summation density); without one the list is
// built with HALF ROWS (set_full_rows(false)): each fluid row ends at wall_end, every
// fluid-fluid pair is listed once, and the list takes about 45 % less memory.
// The cells are numbered column by column (x-major), and so is cell_order, so that a
// strip's particles are one contiguous range once the set is sorted.
//
// FLUID WINDOWS (set_fluid_windows, for the window sweeps of neighbors/window_sweep.hpp):
// the set is sorted by cell column and, within a column, by y (which is also an order
// by cell: the cells of a column are numbered bottom to top), and each fluid particle i
// of column c gets two index ranges that hold every fluid particle it handles:
//   [i + 1, same_end)          its own column, y_j <= y_i + r_s (j > i: below i's own
//                              position in the order are the ones that handle i),
//   [next_begin, next_end)     column c + 1 (periodic), |y_j - y_i| <= r_s,
// r_s = r_c + skin, at the build's positions, each trimmed at its ends to the first and
// last particle within r_s of i in the plane. A pair that comes within r_c before the
// next build was within r_s at the build (the skin test), so its two particles were in
// neighbouring columns (the columns are at least r_s wide) and |dy| <= r_s: every
// handled pair is in a window, and the windows' particles are contiguous, so a pair term
// loads its operands eight at a time instead of gathering them entry by entry. The
// windows also hold wall particles and particles outside the support, which the sweeps
// mask. They match the strips (the handler of a pair is the lower index within a strip,
// else the left strip's particle) for strips of one column and the last strip of two.
// Windows are made only for a set sorted this way, with more than one strip
// (has_windows()); otherwise the terms use the rows.
// CUT PAIRS: a leaflet frame with cut_through removes the fluid pairs across its
// centre line, which the windows, being index ranges, cannot leave out. A list whose
// frames cut makes windows only when every consumer of the fluid pairs sweeps them
// (set_fluid_windows(true, true)); then a fluid particle with a cut pair among its
// candidates (within r_s, at the build) gets empty windows and keeps the pairs it
// handles, cut ones left out, in its row's first segment [begin, ahead_end) as without
// windows -- only the particles within r_s of a centre line, a thin band. A window
// sweep therefore always adds the first row segment too (empty for every other
// particle, whose rows hold no fluid pairs). A pair that was not within r_s at the build
// is not within r_c before the next one, so the windows of the other particles hold no
// cut pair that a sweep would take.
//
// Entries in 2 bytes (COMPACT, the usual case): in a set sorted by cell a neighbour j
// of i lies in i's cell column or the next one either side, so j - i, reduced modulo
// the particle count n to (-n/2, n/2], is at most the particles of three columns in
// size; when that bound fits in 16 bits (up to ~5 000 particles across at a cell of
// ~3 spacings) each entry stores the reduced difference d and j = i + d (mod n): two
// compare-and-adds per entry, about 1 % of the benchmark channel's step. Otherwise
// (or for a set not sorted by cell) entries are 32-bit indices. Either way the rows
// are the same, entry for entry; the pair loops reach them through for_each_entry /
// neighbor, which test once per row which form is in use.
#include <cmath>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "neighbors/cell_grid.hpp"
#include "neighbors/leaflet_faces.hpp"
#include "particles/particle_set.hpp"

namespace dmhs {

class NeighborList {
 public:
  NeighborList(double length, double y_min, double y_max, double radius, double skin,
               std::vector<LeafletFrame> leaflets = {});

  /// Full rows (the default: all three segments) or half rows (no third segment:
  /// end(i) = wall_end(i) for a fluid particle); used from the next build.
  void set_full_rows(bool full) { full_rows_ = full; }
  bool full_rows() const { return full_rows_; }
  /// Ask for fluid windows (see above), from the next cell_order and build.
  /// With only = true every consumer of the fluid pairs uses the windows: when the
  /// build makes them, the fluid rows hold only their wall neighbours (and the fluid
  /// that handles them, with full rows).
  void set_fluid_windows(bool on, bool only = false) {
    windows_wanted_ = on;
    windows_only_ = on && only;
  }
  /// The last build made fluid windows (requested, sorted by column and y, more than
  /// one strip; with a cutting leaflet, for every consumer only: CUT PAIRS above).
  bool has_windows() const { return windows_; }
  /// Fluid particle i's windows (has_windows()): [i + 1, same_end) in its own column,
  /// [next_begin, next_end) in the next.
  /// The fluid rows hold their fluid pairs (false only with windows for every consumer).
  bool fluid_pairs_in_rows() const { return fluid_in_rows_; }
  /// With windows: the end of the fluid pairs a window sweep adds from i's row,
  /// [begin(i), window_row_end(i)) -- the pairs of a particle next to a cutting leaflet
  /// (CUT PAIRS above) on rows without other fluid pairs, none on rows that hold every
  /// pair beside the windows.
  std::uint32_t window_row_end(std::size_t i) const { return fluid_in_rows_ ? begin(i) : ahead_end(i); }
  std::uint32_t window_same_end(std::size_t i) const { return windows_of_[3 * i]; }
  std::uint32_t window_next_begin(std::size_t i) const { return windows_of_[3 * i + 1]; }
  std::uint32_t window_next_end(std::size_t i) const { return windows_of_[3 * i + 2]; }
  /// Replace the leaflet frames (flexible leaflets move); used from the next build.
  void set_leaflets(std::vector<LeafletFrame> leaflets);
  const std::vector<LeafletFrame>& leaflets() const { return leaflets_; }

  /// Permutation that sorts particles by cell (stable, so deterministic), into
  /// order[0, ps.size()).
  void cell_order(const ParticleSet& ps, std::uint32_t* order) const;
  std::vector<std::uint32_t> cell_order(const ParticleSet& ps) const;
  /// Build the list for the current positions (and remember the walls' for the skin
  /// test).
  void build(const ParticleSet& ps);
  /// Report a drift of the fluid: every fluid particle k moved by dt (tx_k, ty_k) with
  /// |(tx_k, ty_k) - (cx, cy)| <= radius, for any centre c the caller chooses (the
  /// integrator's drift: the only way the fluid moves between builds). Walls (leaflet
  /// copies) are measured.
  void add_fluid_drift(double dt, double cx, double cy, double radius);
  /// The same drift cell by cell (a set sorted by cell at the build, as Simulation keeps
  /// it): every fluid particle k of the build's cell c (particles [cell_begin(c),
  /// cell_end(c))) moved by dt t_k with |t_k - (cx, cy)| <= radius. A drift reported for
  /// every cell and then closed by end_cell_drifts() (beside add_fluid_drift, which stays
  /// required) lets needs_rebuild bound each pair by its two cells' spreads instead of
  /// the whole fluid's: in a shear flow a list lasts several times longer. Each cell is
  /// reported by one thread (cells are independent).
  void add_cell_drift(std::uint32_t c, double dt, double cx, double cy, double radius) {
    cell_sx_[c] += dt * cx;
    cell_sy_[c] += dt * cy;
    cell_r_[c] += std::abs(dt) * radius + 2.0 * std::sqrt(2.0) * rounding_;
  }
  void end_cell_drifts() { ++cell_drifts_; }
  std::uint32_t cells() const { return grid_.cells(); }
  /// Index ranges [first, second) of the build's cell order that hold every fluid
  /// particle now in the box [x0, x1] x [y0, y1] (x modulo the period; the box may
  /// reach beyond [0, L)), appended to `out`, one per cell column, not overlapping. The
  /// particles are found by their cells at the build: every fluid displacement d since
  /// then has |d - s| <= R (add_fluid_drift), so the box is widened by R and moved by
  /// -s. Only for a set sorted by cell at that build with every fluid motion since
  /// reported (Simulation); false (out unchanged) where the bound is not finite.
  bool fluid_ranges_in_box(double x0, double x1, double y0, double y1,
                           std::vector<std::pair<std::uint32_t, std::uint32_t>>& out) const;
  /// The wall particles (phase wall) of the last build, in index order.
  const std::vector<std::uint32_t>& wall_particles() const { return walls_; }
  const CellGrid& grid() const { return grid_; }
  std::uint32_t cell_begin(std::uint32_t c) const { return cell_start_[c]; }
  std::uint32_t cell_end(std::uint32_t c) const { return cell_start_[c + 1]; }
  /// The set was sorted by cell at the last build of ps.size() particles (the cell
  /// ranges above are particle indices).
  bool sorted_for(const ParticleSet& ps) const { return built_ && sorted_ && static_cast<std::int64_t>(ps.size()) == n_; }
  /// True once some pair's distance may have changed by more than the skin since the
  /// last build: 2 max_k |d_k - s| > skin for the displacements d_k and a common shift
  /// s, unless the cells' drifts show that no pair can have come within the support
  /// (see needs_rebuild in the .cpp).
  bool needs_rebuild(const ParticleSet& ps) const;

  std::uint32_t begin(std::size_t i) const { return offsets_[i]; }
  std::uint32_t end(std::size_t i) const { return offsets_[i + 1]; }
  /// End of the fluid neighbours particle i handles (see above; = begin(i) for a wall particle).
  std::uint32_t ahead_end(std::size_t i) const { return offsets_[i] + ahead_len_[i]; }
  /// End of the wall neighbours of fluid particle i (= begin(i) for a wall particle).
  std::uint32_t wall_end(std::size_t i) const { return ahead_end(i) + wall_len_[i]; }
  /// Number of strips S (1 or even) and the particles of strip s, in index order of the
  /// build (cell by cell).
  int strips() const { return strips_; }
  /// Strip s is the positions [strip_first(s), strip_last(s)) of the build's cell
  /// order, position k holding particle cell_item(k) (k itself when the set was sorted
  /// by cell at the build, as Simulation keeps it: then no table is stored).
  std::uint32_t strip_first(int s) const { return cell_start_[strip_cell_[static_cast<std::size_t>(s)]]; }
  std::uint32_t strip_last(int s) const { return cell_start_[strip_cell_[static_cast<std::size_t>(s) + 1]]; }
  std::uint32_t cell_item(std::uint32_t k) const { return sorted_ ? k : cell_items_[k]; }
  /// Entry k of row i (begin(i) <= k < end(i)): the neighbour's index.
  std::uint32_t neighbor(std::size_t i, std::uint32_t k) const {
    if (!compact_) return nbr_[k];
    return decode(i, nbr16_[k]);
  }
  /// f(k, j) for the entries k in [first, last) of row i, j = neighbor(i, k): the one
  /// loop over a row's entries (the storage form is tested once, not per entry).
  template <class F>
  void for_each_entry(std::size_t i, std::uint32_t first, std::uint32_t last, F&& f) const {
    if (compact_) {
      // One loop (a second one for rows that cannot wrap made the compiler stop
      // inlining the larger pair bodies: -20 % on the benchmark channel).
      const std::int16_t* d = nbr16_.get();
      for (std::uint32_t k = first; k < last; ++k) f(k, decode(i, d[k]));
    } else {
      const std::uint32_t* j = nbr_.get();
      for (std::uint32_t k = first; k < last; ++k) f(k, j[k]);
    }
  }
  /// True when the last build stored its entries in 2 bytes (see above).
  bool compact() const { return compact_; }
  /// Listed entries (all rows); the storage behind neighbors() is longer by the margin of the build.
  std::size_t pairs() const { return offsets_.empty() ? 0 : offsets_.back(); }
  long long builds() const { return builds_; }
  double length() const { return grid_.length; }

 private:
  std::uint32_t column_major_cell(double x, double y) const;  // cx * ncy + cy
  /// j = i + d (mod n) of a compact entry (|d| <= n / 2).
  std::uint32_t decode(std::size_t i, std::int16_t d) const {
    std::int64_t j = static_cast<std::int64_t>(i) + d;
    j += j < 0 ? n_ : 0;
    j -= j >= n_ ? n_ : 0;
    return static_cast<std::uint32_t>(j);
  }
  CellGrid grid_;
  double search_radius_, skin_;
  std::vector<std::uint32_t> offsets_, cell_start_, cell_items_;
  std::vector<std::uint8_t> near_cut_;       // 1 for a cell whose fluid can have a cut pair (build)
  std::vector<std::uint8_t> cell_has_wall_;  // 1 for a cell holding a wall particle (build, skin test)
  // The rows: allocated without initialisation, so the unused margin is never touched
  // (not resident); nbr_size_ entries, in nbr16_ (compact) or nbr_, the other empty.
  std::unique_ptr<std::uint32_t[]> nbr_;
  std::unique_ptr<std::int16_t[]> nbr16_;
  std::size_t nbr_size_ = 0;
  bool compact_ = false;
  std::int64_t n_ = 0;  // particles at the last build
  // Row segments (see above) as lengths: [begin, begin + ahead_len) handled fluid, then
  // wall_len walls (2 bytes each: a row has tens of entries; build() refuses more than kMaxSegment).
  static constexpr std::size_t kMaxSegment = 65535;
  std::vector<std::uint16_t> ahead_len_, wall_len_;
  bool sorted_ = false;  // the set was sorted by cell at the last build (cell_items_ not kept)
  std::vector<std::uint32_t> strip_cell_;  // first cell (x-major) of each strip, and ncx * ncy at the end
  int strips_ = 1;
  // The skin test's memory (needs_rebuild): the walls' positions at the last build, and
  // the fluid drifts reported since -- the sum s of dt times each drift's centre and
  // the sum R of dt times its radius (plus the positions' rounding), so that every
  // fluid displacement satisfies |d_k - s| <= R.
  std::vector<std::uint32_t> walls_;
  std::vector<double> wall_x0_, wall_y0_;
  double drift_sx_ = 0, drift_sy_ = 0, drift_r_ = 0;
  // ... and per cell of the build (add_cell_drift): the sums S_c = sum dt c and R_c =
  // sum dt h of its fluid's drifts; drifts reported whole and cell by cell since.
  std::vector<double> cell_sx_, cell_sy_, cell_r_;
  long long fluid_drifts_ = 0, cell_drifts_ = 0;
  /// The cell bound (needs_rebuild): false when every pair of cells shows that no pair
  /// of particles can have come within the support.
  bool cells_need_rebuild(double global_bound) const;
  double rounding_ = 0;  // rounding of one drift of a position, 2^-52 max |x| [m]
  bool built_ = false;
  std::vector<std::size_t> block_size_, region_begin_;  // per thread block of rows: entries last build, region in nbr_ (see build)
  std::vector<LeafletFrame> leaflets_;
  std::vector<std::int8_t> face_memo_;  // build's scratch: per particle and leaflet, the nearest face (-1: not yet)
  bool cut_through_ = false;  // some frame cuts fluid-fluid pairs
  bool full_rows_ = true;     // fluid rows keep their third segment (see above)
  bool windows_wanted_ = false, windows_only_ = false, windows_ = false;
  bool fluid_in_rows_ = true;  // the last build listed the fluid pairs in the rows  // fluid windows asked for / made at the last build
  std::vector<std::uint32_t> windows_of_;        // same_end, next_begin, next_end of each particle
  /// Make the windows for the build's set (sorted by cell); false (none made) if a
  /// column is not sorted by y.
  bool build_windows(const ParticleSet& ps);
  long long builds_ = 0;
};

/// A sweep of the fluid rows' fluid pairs on a list that left them out (every consumer
/// was to use the windows): a programming error; prints which term and aborts.
[[noreturn]] void fluid_rows_misuse(const char* who);

/// A whole-neighbourhood visit of fluid particle i on a list built with half rows: a
/// programming error (the visit would see half the neighbours); prints and aborts.
[[noreturn]] void half_row_misuse(std::size_t i);

}  // namespace dmhs
