// Neighbour search (Simulation::build_neighbours): wrap positions into the cell, reorder the
// particle rows spatially now and then, bin particles in fractional coordinates, list every
// pair within r1 + r2 + skin once (first < second) with its periodic image, and carry the
// per-contact history of the old list over by a sorted merge. Cells with fewer than three bins
// along a direction fall back to an all-pairs minimum-image search.
#include <graintrace/core/error.hpp>
#include <graintrace/dem/simulation.hpp>

#include "simulation_detail.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace graintrace::dem {

namespace {

/// Reorder every per-pair array so that pair k of the result is pair order[k] of the input.
void permute_pairs(ContactStore& s, const std::vector<std::int32_t>& order) {
  ContactStore out = s;  // same layout
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto o = static_cast<std::size_t>(order[k]);
    out.first[k] = s.first[o];
    out.second[k] = s.second[o];
    out.image[k] = s.image[o];
    out.copy_state(s, o, k);
  }
  out.first_begin.swap(s.first_begin);
  out.second_begin.swap(s.second_begin);
  out.second_pairs.swap(s.second_pairs);
  s = std::move(out);
}

/// Order of the pairs sorted by (first, second).
std::vector<std::int32_t> pair_sort_order(const ContactStore& s) {
  std::vector<std::int32_t> order(s.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
    const auto ua = static_cast<std::size_t>(a);
    const auto ub = static_cast<std::size_t>(b);
    return s.first[ua] != s.first[ub] ? s.first[ua] < s.first[ub] : s.second[ua] < s.second[ub];
  });
  return order;
}

struct Candidate {
  std::int32_t second;
  std::uint8_t image;
};

}  // namespace

void Simulation::build_neighbours() {
  Particles& p = sys_.particles;
  ContactStore& s = sys_.contacts;
  const geom::PeriodicCell& cell = sys_.cell;
  const std::size_t n = p.size();

  // 1. Wrap positions into the cell. Pairs are keyed by rows, so images need no bookkeeping.
  // (Cluster scenes bin and wrap the bodies; a member pair takes its bodies' image.)
  for (std::size_t b = 0; b < n; ++b) p.position[b] = cell.wrap(p.position[b]).position;

  const double cutoff = neighbour_cutoff();
  const Vec3 widths = cell.face_widths();
  int bins[3];
  for (int a = 0; a < 3; ++a) {
    if (!(widths[a] > 0.0) || !std::isfinite(widths[a])) {
      std::ostringstream msg;
      msg << "neighbour search: the cell has collapsed (width " << widths[a] << " m along lattice vector " << a + 1
          << "): the cell strain per step (loading rate x time step) is far too large";
      throw numerical_failure(msg.str());
    }
    if (widths[a] < 2.0 * cutoff) {
      std::ostringstream msg;
      msg << "neighbour search: the cell is " << widths[a] << " m wide along lattice vector " << a + 1
          << ", less than twice the neighbour cutoff " << cutoff
          << " m (2 x largest radius + skin); use a larger cell";
      throw bad_input(msg.str());
    }
    bins[a] = std::max(1, static_cast<int>(std::floor(widths[a] / cutoff)));
  }
  const bool use_bins = bins[0] >= 3 && bins[1] >= 3 && bins[2] >= 3;
  const std::int32_t bin_count = bins[0] * bins[1] * bins[2];

  // 2. Fractional coordinates and bins.
  scratch_fractional_.resize(n);
  scratch_bin_.resize(n);
  auto bin_of = [&](const Vec3& frac, int a) {
    return std::clamp(static_cast<int>(frac[a] * bins[a]), 0, bins[a] - 1);
  };
  auto compute_bins = [&]() {
    for (std::size_t b = 0; b < n; ++b) {
      const Vec3 frac = cell.to_fractional(p.position[b]);
      scratch_fractional_[b] = frac;
      scratch_bin_[b] = bin_of(frac, 0) + bins[0] * (bin_of(frac, 1) + bins[1] * bin_of(frac, 2));
    }
  };
  compute_bins();

  // 3. Spatial reordering: rows sorted by bin, pair indices remapped (history follows).
  const bool reorder = options_.reorder_interval > 0 &&
                       (rebuild_count_ == 0 || rebuilds_since_reorder_ >= options_.reorder_interval);
  if (reorder) {
    std::vector<std::int32_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
      return scratch_bin_[static_cast<std::size_t>(a)] < scratch_bin_[static_cast<std::size_t>(b)];
    });
    std::vector<std::int32_t> new_row(n);
    for (std::size_t k = 0; k < n; ++k) new_row[static_cast<std::size_t>(order[k])] = static_cast<std::int32_t>(k);
    const MemberLayout old_members = clusters_ ? members_ : MemberLayout{};
    p.permute(order);
    // Pair rows: bodies, or (cluster scenes) members, remapped through their bodies' new rows.
    std::vector<std::int32_t> new_pair_row;
    if (clusters_) {
      const MemberLayout moved = member_layout(sys_);
      new_pair_row.resize(old_members.size());
      for (std::size_t k = 0; k < old_members.size(); ++k) {
        const auto body = static_cast<std::size_t>(new_row[static_cast<std::size_t>(old_members.body[k])]);
        new_pair_row[k] = moved.begin[body] + old_members.index[k];
      }
    } else {
      new_pair_row = new_row;
    }
    for (std::size_t pr = 0; pr < s.size(); ++pr) {
      std::int32_t a = new_pair_row[static_cast<std::size_t>(s.first[pr])];
      std::int32_t b = new_pair_row[static_cast<std::size_t>(s.second[pr])];
      if (a > b) {
        // Swap roles: vectors defined as "first on second" or "first to second" change sign.
        std::swap(a, b);
        s.reverse(pr);
      }
      s.first[pr] = a;
      s.second[pr] = b;
    }
    permute_pairs(s, pair_sort_order(s));
    update_caches();
    compute_bins();
    rebuilds_since_reorder_ = 0;
  }
  if (clusters_) update_member_motion();

  // 4. Counting sort of particles into bins.
  std::vector<std::int32_t> bin_start(static_cast<std::size_t>(bin_count) + 1, 0);
  std::vector<std::int32_t> bin_members(n);
  for (std::size_t b = 0; b < n; ++b) ++bin_start[static_cast<std::size_t>(scratch_bin_[b]) + 1];
  for (std::int32_t k = 0; k < bin_count; ++k) bin_start[static_cast<std::size_t>(k) + 1] += bin_start[static_cast<std::size_t>(k)];
  {
    std::vector<std::int32_t> fill(bin_start.begin(), bin_start.end() - 1);
    for (std::size_t b = 0; b < n; ++b) {
      bin_members[static_cast<std::size_t>(fill[static_cast<std::size_t>(scratch_bin_[b])]++)] = static_cast<std::int32_t>(b);
    }
  }

  // 5. New pair list, sorted by (first, second).
  std::vector<std::int32_t> new_first;
  std::vector<std::int32_t> new_second;
  std::vector<std::uint8_t> new_image;
  new_first.reserve(s.size() + n);
  new_second.reserve(s.size() + n);
  new_image.reserve(s.size() + n);
  std::vector<Candidate> candidates;
  const Vec3* x = p.position.data();
  const double* r = clusters_ ? outer_radius_.data() : p.radius.data();
  for (std::size_t i = 0; i < n; ++i) {
    candidates.clear();
    const Vec3& xi = x[i];
    auto consider = [&](std::size_t j, int na, int nb, int nc) {
      const std::uint8_t img = image_index(na, nb, nc);
      const Vec3 branch = x[j] + cell.image_offset(image_shift(img)) - xi;
      const double reach = r[i] + r[j] + skin_;
      if (branch.squaredNorm() < reach * reach) candidates.push_back({static_cast<std::int32_t>(j), img});
    };
    if (use_bins) {
      const Vec3& fi = scratch_fractional_[i];
      const int b0 = bin_of(fi, 0);
      const int b1 = bin_of(fi, 1);
      const int b2 = bin_of(fi, 2);
      for (int d2 = -1; d2 <= 1; ++d2) {
        int c2 = b2 + d2;
        const int n2 = c2 < 0 ? -1 : (c2 >= bins[2] ? 1 : 0);
        c2 -= n2 * bins[2];
        for (int d1 = -1; d1 <= 1; ++d1) {
          int c1 = b1 + d1;
          const int n1 = c1 < 0 ? -1 : (c1 >= bins[1] ? 1 : 0);
          c1 -= n1 * bins[1];
          for (int d0 = -1; d0 <= 1; ++d0) {
            int c0 = b0 + d0;
            const int n0 = c0 < 0 ? -1 : (c0 >= bins[0] ? 1 : 0);
            c0 -= n0 * bins[0];
            const std::size_t bin = static_cast<std::size_t>(c0 + bins[0] * (c1 + bins[1] * c2));
            for (std::int32_t k = bin_start[bin]; k < bin_start[bin + 1]; ++k) {
              const auto j = static_cast<std::size_t>(bin_members[static_cast<std::size_t>(k)]);
              if (j > i) consider(j, n0, n1, n2);
            }
          }
        }
      }
    } else {
      for (std::size_t j = i + 1; j < n; ++j) {
        const Vec3 ds = scratch_fractional_[j] - scratch_fractional_[i];
        consider(j, -static_cast<int>(std::lround(ds[0])), -static_cast<int>(std::lround(ds[1])),
                 -static_cast<int>(std::lround(ds[2])));
      }
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& a, const Candidate& b) { return a.second < b.second; });
    if (!clusters_) {
      for (const Candidate& c : candidates) {
        new_first.push_back(static_cast<std::int32_t>(i));
        new_second.push_back(c.second);
        new_image.push_back(c.image);
      }
      continue;
    }
    // Cluster scenes: member pairs of neighbouring bodies (never two members of one body)
    // within their radii plus the skin, in (first member, second member) order.
    for (std::int32_t k = members_.begin[i]; k < members_.begin[i + 1]; ++k) {
      const Vec3& xk = member_position_[static_cast<std::size_t>(k)];
      const double rk = members_.radius[static_cast<std::size_t>(k)];
      for (const Candidate& c : candidates) {
        const Vec3 offset = cell.image_offset(image_shift(c.image));
        const auto j = static_cast<std::size_t>(c.second);
        for (std::int32_t m = members_.begin[j]; m < members_.begin[j + 1]; ++m) {
          const Vec3 branch = member_position_[static_cast<std::size_t>(m)] + offset - xk;
          const double reach = rk + members_.radius[static_cast<std::size_t>(m)] + skin_;
          if (branch.squaredNorm() < reach * reach) {
            new_first.push_back(k);
            new_second.push_back(m);
            new_image.push_back(c.image);
          }
        }
      }
    }
  }

  // 6. Merge the history of the old list into the new one.
  ContactStore next;
  next.set_history_layout(s.history_fields());
  next.resize(new_first.size());
  next.first.swap(new_first);
  next.second.swap(new_second);
  next.image.swap(new_image);
  {
    std::size_t o = 0;
    const std::size_t old_count = s.size();
    for (std::size_t k = 0; k < next.size() && o < old_count; ++k) {
      const auto key_less = [&](std::size_t old_pair) {
        return s.first[old_pair] != next.first[k] ? s.first[old_pair] < next.first[k]
                                                  : s.second[old_pair] < next.second[k];
      };
      while (o < old_count && key_less(o)) ++o;
      if (o < old_count && s.first[o] == next.first[k] && s.second[o] == next.second[k]) {
        next.copy_state(s, o, k);
        ++o;
      }
    }
  }

  // 7. Per-body (cluster scenes: per-member) index for the gather.
  const std::size_t rows = contact_rows();
  next.first_begin.assign(rows + 1, 0);
  next.second_begin.assign(rows + 1, 0);
  for (std::size_t k = 0; k < next.size(); ++k) {
    ++next.first_begin[static_cast<std::size_t>(next.first[k]) + 1];
    ++next.second_begin[static_cast<std::size_t>(next.second[k]) + 1];
  }
  for (std::size_t b = 0; b < rows; ++b) {
    next.first_begin[b + 1] += next.first_begin[b];
    next.second_begin[b + 1] += next.second_begin[b];
  }
  next.second_pairs.resize(next.size());
  {
    std::vector<std::int32_t> fill(next.second_begin.begin(), next.second_begin.end() - 1);
    for (std::size_t k = 0; k < next.size(); ++k) {
      next.second_pairs[static_cast<std::size_t>(fill[static_cast<std::size_t>(next.second[k])]++)] =
          static_cast<std::int32_t>(k);
    }
  }
  s = std::move(next);

  // 8. Reference state for the rebuild criterion.
  build_position_ = clusters_ ? member_position_ : p.position;
  build_inverse_lattice_ = cell.inverse_lattice();
  max_drift2_ = 0.0;
  ++rebuild_count_;
  ++rebuilds_since_reorder_;
  update_pair_constants();
}

}  // namespace graintrace::dem
