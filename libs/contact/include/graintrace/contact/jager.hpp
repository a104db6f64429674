// The `jager` contact model: Hertz normal force and the full Cattaneo-Mindlin tangential
// response under arbitrary sequences of normal and tangential motion (Jäger 1999, Arch. Appl.
// Mech. 69:181-203; Jäger 2005 ch. 4 and 7; Kuhn 2011, IJNME 88:66-82), for like grains (no
// normal-tangential coupling) and without twisting or rolling tractions, as the paper ran it.
//
// Jäger's superposition of Cattaneo-Mindlin solutions is written here in the equivalent form
// of the method of dimensionality reduction (Popov & Heß 2015, "Method of Dimensionality
// Reduction in Contact Mechanics and Friction", ch. 4-5, which shows it exact for these
// histories): the contact is a row of independent springs at depths zeta = x^2 / R* in
// [0, delta]; the spring at depth zeta came into contact when the overlap passed zeta, stores
// the tangential displacement w(zeta) = S - Phi(zeta) (S: the tangential displacement of second
// relative to first since the first touch, Phi: where that spring would be unstressed) and may
// not exceed the Coulomb limit |w| <= mu kappa (delta - zeta), kappa = (2 - nu) / (2 (1 - nu)).
// Then T = -4 G* sqrt(R*) [2 sqrt(delta) S - I1], E_t = 2 G* sqrt(R*) [2 sqrt(delta) |S|^2
// - 2 S . I1 + I2], with I1 = int Phi zeta^-1/2, I2 = int |Phi|^2 zeta^-1/2 over [0, delta].
//
// Phi is piecewise linear: a stack of "legs" (breakpoints zeta_k, Phi_k, bottom at zeta = 0)
// ending at the apex (delta, S). Each breakpoint keeps the integrals from 0 to itself, so force
// and energy cost O(1). A step follows the straight path from (delta_old, S_old) to
// (delta, S): the old apex becomes a breakpoint (loading pushes a leg), breakpoints beyond the
// new overlap leave contact (unloading pops them), and breakpoints outside the new Coulomb
// cone |S - Phi| <= mu kappa (delta - zeta) slip and are popped; the slipped part becomes the
// cone generator from the crossing point to the apex (a slip leg, slope mu kappa). Every leg is
// pushed once and popped at most once: amortised O(1) per contact step. In one tangential
// direction this is exactly Jäger's (and Mindlin-Deresiewicz's) solution; for turning
// tangential paths the slipped annulus is taken to slip in one direction (that of the first
// breakpoint left inside the cone), the approximation Kuhn's legs also make.
//
// The legs live in a contact frame (e1, e2 = h n x e1) carried with the pair by the same
// tumble + twirl rotation as the incremental models' force, so they are never projected or
// rescaled. The friction work is the work the bodies do on the springs over the step (the
// trapezoid of the old and new force, as velocity Verlet applies it) minus the change of
// their stored energy: springs that slip or leave contact dissipate, stuck ones do not.
//
// Memory budget: at most k_max_legs breakpoints (jager_max_legs may lower it). A new leg whose
// slope dPhi/dzeta differs from the previous leg's by less than jager_merge_tolerance x mu kappa
// is merged into it; when the budget is full the interior breakpoint whose removal moves Phi
// least is dropped (Kuhn 2011 merges nearly collinear legs the same way). tests/contact/test_jager.cpp measures the error.
#pragma once
#include <graintrace/contact/hertz_mindlin.hpp>
#include <graintrace/contact/kinematics.hpp>
#include <graintrace/contact/law.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

namespace graintrace::contact {

struct JagerModel {
  static constexpr int k_max_legs = 12;  ///< breakpoints a contact can hold (compile-time budget)

  static constexpr std::string_view name = "jager";
  static constexpr std::string_view description =
      "Hertz normal, full Cattaneo-Mindlin tangential history (Jager superposition: stack of loading legs in a "
      "co-rotating contact frame), Coulomb slip at mu f_n";
  static constexpr std::array<LawParam, 5> parameters = {
      k_shear_modulus, k_poisson_ratio, k_friction,
      LawParam{"jager_max_legs", "1", 12.0, 2.0, static_cast<double>(k_max_legs), false,
               "memory budget: loading legs kept per contact (at most 12)", LawParamKind::integer},
      LawParam{"jager_merge_tolerance", "1", 1.0e-3, 0.0, 1.0, false,
               "merge a new leg into the previous one when their slopes dPhi/dzeta differ by less than this x mu kappa "
               "(0: only exact continuations)"}};
  static constexpr std::array<HistoryField, 10> history_fields = {
      HistoryField{"tangential_force", "N", 3, true, "elastic tangential force on the second body at the last step"},
      HistoryField{"frame_axis", "1", 3, true, "contact-frame axis e1 (unit, in the contact plane)"},
      HistoryField{"frame_handedness", "1", 1, true, "h in e2 = h n x e1"},
      HistoryField{"slip", "m", 2, false, "S: tangential displacement of second relative to first since first touch, frame coordinates"},
      HistoryField{"legs", "1", 1, false, "number of breakpoints held"},
      HistoryField{"tangential_energy", "J", 1, false, "stored tangential elastic energy at the last step"},
      HistoryField{"leg_depth", "m", k_max_legs, false, "breakpoint depth zeta_k (overlap at which its springs entered)"},
      HistoryField{"leg_position", "m", 2 * k_max_legs, false, "breakpoint Phi_k, frame coordinates (x, y per leg)"},
      HistoryField{"leg_integral", "m1.5", 2 * k_max_legs, false, "int_0^zeta_k Phi zeta^-1/2 dzeta, frame coordinates"},
      HistoryField{"leg_integral_square", "m2.5", k_max_legs, false, "int_0^zeta_k |Phi|^2 zeta^-1/2 dzeta"}};

  /// The per-contact history (field order as history_fields). Scalar only (see max_lanes).
  template <class T>
  struct History {
    V3<T> tangential_force;
    V3<T> frame_axis;
    T frame_handedness;
    T slip[2];
    T legs;
    T tangential_energy;
    T leg_depth[k_max_legs];
    T leg_position[2 * k_max_legs];
    T leg_integral[2 * k_max_legs];
    T leg_integral_square[k_max_legs];
  };
  /// The leg stack is data-dependent (pushes, pops, merges): evaluate runs one contact at a time.
  static constexpr int max_lanes = 1;

  struct Constants {
    double effective_young;  ///< E*, Pa
    double effective_shear;  ///< G*, Pa
    double friction;         ///< mu, 1
    double mu_kappa;         ///< mu (2 - nu) / (2 (1 - nu)): Coulomb slope of a spring's displacement vs depth, 1
    double shear_modulus;    ///< G, Pa
    double poisson_ratio;    ///< nu, 1
    int max_legs;            ///< budget, <= k_max_legs
    double merge_tolerance;  ///< 1
  };

  [[nodiscard]] static Constants prepare(const ContactLaw& law) {
    const double g = law.value("shear_modulus");
    const double nu = law.value("poisson_ratio");
    const double mu = law.value("friction");
    return {effective_young_modulus(g, nu),
            effective_shear_modulus(g, nu),
            mu,
            mu * (2.0 - nu) / (2.0 * (1.0 - nu)),
            g,
            nu,
            static_cast<int>(law.value("jager_max_legs")),
            law.value("jager_merge_tolerance")};
  }

  // ---- the leg stack ------------------------------------------------------------------------
  /// A breakpoint with its integrals from 0.
  struct Leg {
    double depth;        ///< zeta, m
    double p[2];         ///< Phi, m
    double i1[2];        ///< int Phi zeta^-1/2, m^1.5
    double i2;           ///< int |Phi|^2 zeta^-1/2, m^2.5
  };

  /// Integrals over [a, b] of Phi zeta^-1/2 and |Phi|^2 zeta^-1/2 for Phi linear from pa at a
  /// to pb at b, in forms that stay accurate for b - a << a (short per-step legs).
  struct Segment {
    double i1[2];
    double i2;
  };
  /// Weights of int_a^b (1, s, s^2) zeta^-1/2 dzeta with s = (zeta - a)/(b - a): j0, w1, w2.
  /// sa = sqrt(a) and sb = sqrt(b) are given: a stack's consecutive segments share them.
  static void segment_weights(double a, double b, double sa, double sb, double& j0, double& w1, double& w2) {
    const double d = sb + sa > 0.0 ? (b - a) / (sb + sa) : 0.0;  // sqrt(b) - sqrt(a)
    j0 = 2.0 * d;
    const double den = d + 2.0 * sa;
    if (den > 0.0) {
      // One division: the constants' and den's reciprocals multiply (each divide is 13 cycles
      // of latency on the model's critical path; this differs from dividing by at most an ulp).
      constexpr double k_third = 1.0 / 3.0, k_fifth = 1.0 / 5.0, k_four_thirds = 4.0 / 3.0;
      const double inverse = 1.0 / den;
      w1 = 2.0 * d * (d * k_third + sa) * inverse;
      w2 = 2.0 * d * (d * d * k_fifth + sa * d + a * k_four_thirds) * (inverse * inverse);
    } else {
      w1 = w2 = 0.0;
    }
  }
  [[nodiscard]] static Segment segment(double a, double b, double sa, double sb, const double pa[2],
                                       const double pb[2]) {
    double j0 = 0.0, w1 = 0.0, w2 = 0.0;
    segment_weights(a, b, sa, sb, j0, w1, w2);
    const double dx = pb[0] - pa[0];
    const double dy = pb[1] - pa[1];
    Segment s;
    s.i1[0] = pa[0] * j0 + dx * w1;
    s.i1[1] = pa[1] * j0 + dy * w1;
    s.i2 = (pa[0] * pa[0] + pa[1] * pa[1]) * j0 + 2.0 * (pa[0] * dx + pa[1] * dy) * w1 + (dx * dx + dy * dy) * w2;
    return s;
  }

  /// A contact's stack, worked on in place in its history record (the record's leg arrays, no
  /// copy: loading and storing a working copy was a fifth of the model's time). Slots above
  /// the final size that this evaluation used, or that the record held before, are zeroed by
  /// finish(), so a record's bits are its state.
  struct Stack {
    History<double>& h;
    int size;
    int high_water;  ///< slots [0, high_water) may hold data: zeroed above size by finish()

    explicit Stack(History<double>& record) : h(record), size(static_cast<int>(record.legs)), high_water(size) {}

    [[nodiscard]] Leg get(int k) const {
      return {h.leg_depth[k],
              {h.leg_position[2 * k], h.leg_position[2 * k + 1]},
              {h.leg_integral[2 * k], h.leg_integral[2 * k + 1]},
              h.leg_integral_square[k]};
    }
    void set(int k, const Leg& l) {
      h.leg_depth[k] = l.depth;
      h.leg_position[2 * k] = l.p[0];
      h.leg_position[2 * k + 1] = l.p[1];
      h.leg_integral[2 * k] = l.i1[0];
      h.leg_integral[2 * k + 1] = l.i1[1];
      h.leg_integral_square[k] = l.i2;
    }
    /// The stack is `count` legs long from here on (a pop, or a reset to the bottom leg).
    void resize(int count) {
      size = count;
      high_water = std::max(high_water, size);
    }
    [[nodiscard]] Leg top() const { return get(size - 1); }
    [[nodiscard]] double depth(int k) const { return h.leg_depth[k]; }
    [[nodiscard]] double px(int k) const { return h.leg_position[2 * k]; }
    [[nodiscard]] double py(int k) const { return h.leg_position[2 * k + 1]; }

    /// Record the size and zero the slots no longer used.
    void finish() {
      h.legs = size;
      for (int k = size; k < high_water; ++k) set(k, Leg{0.0, {0.0, 0.0}, {0.0, 0.0}, 0.0});
    }
    /// Recompute the integrals of legs [from, size) from their predecessors.
    void integrate_from(int from) {
      const int first = std::max(from, 1);
      double root_a = first < size ? std::sqrt(depth(first - 1)) : 0.0;
      for (int k = first; k < size; ++k) {
        const double pa[2] = {px(k - 1), py(k - 1)};
        const double pb[2] = {px(k), py(k)};
        const double root_b = std::sqrt(depth(k));
        const Segment s = segment(depth(k - 1), depth(k), root_a, root_b, pa, pb);
        root_a = root_b;
        h.leg_integral[2 * k] = h.leg_integral[2 * (k - 1)] + s.i1[0];
        h.leg_integral[2 * k + 1] = h.leg_integral[2 * (k - 1) + 1] + s.i1[1];
        h.leg_integral_square[k] = h.leg_integral_square[k - 1] + s.i2;
      }
      if (from <= 0 && size > 0) h.leg_integral[0] = h.leg_integral[1] = h.leg_integral_square[0] = 0.0;
    }
    /// What dropping breakpoint k moves Phi by, |Phi_k - line(Phi_{k-1} -> next)| at zeta_k,
    /// as the fraction num / den of its square with num = |E|^2, den = span^2 (E: that
    /// deviation times span = next_depth - zeta_{k-1}), so that candidates compare by
    /// multiplication, without a division or a root. `next` is the breakpoint (depth, p).
    struct Deviation {
      double num;
      double den;
      [[nodiscard]] bool below(const Deviation& o) const { return num * o.den < o.num * den; }
    };
    [[nodiscard]] Deviation deviation(int k, double next_depth, double next_x, double next_y) const {
      const double span = next_depth - depth(k - 1);
      if (!(span > 0.0)) return {0.0, 1.0};
      const double rise = depth(k) - depth(k - 1);
      const double ex = (px(k) - px(k - 1)) * span - rise * (next_x - px(k - 1));
      const double ey = (py(k) - py(k - 1)) * span - rise * (next_y - py(k - 1));
      return {ex * ex + ey * ey, span * span};
    }
    /// Whether leg k bends the profile by at most `tolerance` x mu kappa:
    /// |slope(k-1 -> k) - slope(k -> next)| <= tolerance mu kappa, written as
    /// |(Phi_k - Phi_{k-1}) d2 - (p - Phi_k) d1|^2 <= (tolerance mu kappa d1 d2)^2 (no division,
    /// no root), `next` being the breakpoint (depth, p).
    [[nodiscard]] bool straight(int k, double next_depth, const double p[2], double mu_kappa, double tolerance) const {
      const double d1 = depth(k) - depth(k - 1);
      const double d2 = next_depth - depth(k);
      if (!(d1 > 0.0) || !(d2 > 0.0) || !(mu_kappa > 0.0)) return false;
      const double gx = (px(k) - px(k - 1)) * d2 - (p[0] - px(k)) * d1;
      const double gy = (py(k) - py(k - 1)) * d2 - (p[1] - py(k)) * d1;
      const double limit = tolerance * mu_kappa * d1 * d2;
      return gx * gx + gy * gy <= limit * limit;
    }
    /// Push breakpoint (depth, p): the top breakpoint is dropped when the new leg continues the
    /// top leg's slope within tolerance (x mu kappa); when the budget is full, the interior
    /// breakpoint whose removal moves Phi least is dropped first (the new breakpoint being the
    /// successor of the top one), so the record's k_max_legs slots always suffice.
    void push(double new_depth, const double p[2], const Constants& c) {
      if (size >= 2 && straight(size - 1, new_depth, p, c.mu_kappa, c.merge_tolerance)) --size;
      int from = size;
      if (size + 1 > c.max_legs) {
        auto next_of = [&](int k, double& d, double& x, double& y) {
          if (k + 1 < size) {
            d = depth(k + 1), x = px(k + 1), y = py(k + 1);
          } else {
            d = new_depth, x = p[0], y = p[1];
          }
        };
        double d = 0.0, x = 0.0, y = 0.0;
        next_of(1, d, x, y);
        int best = 1;
        Deviation best_deviation = deviation(1, d, x, y);
        for (int k = 2; k < size; ++k) {
          next_of(k, d, x, y);
          const Deviation dk = deviation(k, d, x, y);
          if (dk.below(best_deviation)) {
            best_deviation = dk;
            best = k;
          }
        }
        for (int k = best; k + 1 < size; ++k) {
          h.leg_depth[k] = h.leg_depth[k + 1];
          h.leg_position[2 * k] = h.leg_position[2 * (k + 1)];
          h.leg_position[2 * k + 1] = h.leg_position[2 * (k + 1) + 1];
        }
        --size;
        from = best;
      }
      h.leg_depth[size] = new_depth;
      h.leg_position[2 * size] = p[0];
      h.leg_position[2 * size + 1] = p[1];
      resize(size + 1);
      integrate_from(from);
    }
  };

  /// The point on the line from leg `inside` (within the cone) to `outside` where it meets
  /// the Coulomb cone of apex (delta, s): |s - Phi| = mu kappa (delta - zeta). Returns t in [0, t_max].
  [[nodiscard]] static double cone_crossing(const Leg& inside, const Leg& outside, double delta, const double s[2],
                                            double mu_kappa) {
    const double dz = outside.depth - inside.depth;
    const double t_max = dz > 0.0 ? std::min(1.0, (delta - inside.depth) / dz) : 1.0;
    const double ax = s[0] - inside.p[0], ay = s[1] - inside.p[1];
    const double bx = inside.p[0] - outside.p[0], by = inside.p[1] - outside.p[1];
    const double r0 = mu_kappa * (delta - inside.depth);
    const double r1 = mu_kappa * dz;
    auto excess = [&](double t) {  // > 0 outside the cone
      const double x = ax + t * bx, y = ay + t * by;
      const double r = r0 - r1 * t;
      return x * x + y * y - r * std::abs(r);
    };
    // Quadratic |A + t B|^2 = (r0 - r1 t)^2 on [0, t_max], with bisection as the safeguard.
    const double qa = bx * bx + by * by - r1 * r1;
    const double qb = 2.0 * (ax * bx + ay * by + r0 * r1);
    const double qc = ax * ax + ay * ay - r0 * r0;
    auto in_range = [&](double t) { return t >= 0.0 && t <= t_max && std::isfinite(t); };
    double t = -1.0;
    if (std::abs(qa) <= 1e-12 * (std::abs(qb) + std::abs(qc))) {
      if (qb != 0.0) t = -qc / qb;
    } else {
      const double disc = qb * qb - 4.0 * qa * qc;
      if (disc >= 0.0) {
        const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
        const double t1 = q / qa;
        const double t2 = q != 0.0 ? qc / q : -1.0;
        if (in_range(t1) && (!in_range(t2) || t1 < t2)) {
          t = t1;
        } else if (in_range(t2)) {
          t = t2;
        }
      }
    }
    if (!in_range(t) || std::abs(excess(t)) > 1e-9 * (r0 * r0 + ax * ax + ay * ay)) {
      double lo = 0.0, hi = t_max;  // excess(lo) <= 0 < excess(hi)
      for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
        const double mid = 0.5 * (lo + hi);
        (excess(mid) > 0.0 ? hi : lo) = mid;
      }
      t = lo;
    }
    return t;
  }

  /// Hertz normal force and stiffness and Mindlin's no-slip k_t, with the contact radius
  /// a = sqrt(R*) sqrt(delta) (the roots the tangential integrals use).
  template <class T>
  [[nodiscard]] static NormalLaw<T> normal(const Constants& c, const PairKinematics<T>& k) {
    using namespace simd;
    const T a = sqrt(k.effective_radius) * sqrt(k.overlap);
    return {4.0 / 3.0 * c.effective_young * a * k.overlap, 2.0 * c.effective_young * a, 8.0 * c.effective_shear * a};
  }

  /// Forces of a touching pair (k.overlap > 0); updates `history`.
  [[nodiscard]] static ModelOutput<double> evaluate(const Constants& c, const PairKinematics<double>& k,
                                                    History<double>& h) {
    using namespace simd;
    const V3<double>& n = k.normal;
    const double delta = k.overlap;
    const double sqrt_r = std::sqrt(k.effective_radius);
    const double mk = c.mu_kappa;
    Stack st(h);
    double delta_old = k.previous_overlap;
    double s_old[2];
    double energy_old;
    double t_old[2] = {0.0, 0.0};
    V3<double> e1;
    if (delta_old <= 0.0 || h.legs == 0.0) {
      // First touch, or a zeroed record (a contact the frictionless path carried without
      // history): no spring is stressed. A touching contact keeps its overlap, so step 1
      // below pushes the unstressed profile Phi = 0 over [0, delta_old].
      delta_old = std::max(delta_old, 0.0);
      s_old[0] = s_old[1] = 0.0;
      energy_old = 0.0;
      const double ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
      const V3<double> axis = ax <= ay && ax <= az ? V3<double>{1, 0, 0} : (ay <= az ? V3<double>{0, 1, 0} : V3<double>{0, 0, 1});
      e1 = axpy(axis, -dot(axis, n), n);
      h.frame_handedness = 1.0;
      st.resize(1);
      st.set(0, Leg{0.0, {0.0, 0.0}, {0.0, 0.0}, 0.0});
    } else {
      s_old[0] = h.slip[0];
      s_old[1] = h.slip[1];
      energy_old = h.tangential_energy;
      // The last force in frame coordinates (the frame turns with the pair, so they persist).
      const V3<double> e2_old = scale(h.frame_handedness, cross(k.previous_normal, h.frame_axis));
      t_old[0] = dot(h.tangential_force, h.frame_axis);
      t_old[1] = dot(h.tangential_force, e2_old);
      e1 = carry_with_contact_plane(h.frame_axis, k.previous_normal, n, k.twirl_angle);
      e1 = axpy(e1, -dot(e1, n), n);  // keep it in the plane against rounding drift
    }
    e1 = scale(1.0 / std::sqrt(norm2(e1)), e1);
    const V3<double> e2 = scale(h.frame_handedness, cross(n, e1));

    // The tangential increment of the step, in frame coordinates.
    const double vn = dot(k.relative_velocity, n);
    const V3<double> vt = axpy(k.relative_velocity, -vn, n);
    const double du[2] = {dot(vt, e1) * k.time_step, dot(vt, e2) * k.time_step};
    double s[2] = {s_old[0] + du[0], s_old[1] + du[1]};

    // 1. The old apex becomes a breakpoint of the trial profile (loading). It is the trial
    //    profile's top, so it is the first that steps 2 and 3 would pop; it is pushed (merged
    //    or evicting, as push does) only if it stays, and a step whose apex slips at once (the
    //    rim of a partial slip, most steps of a sheared contact) neither evicts a breakpoint
    //    nor merges the top one on its account.
    Leg popped{};
    bool any_popped = false;
    if (st.depth(st.size - 1) < delta_old) {
      const double x = s[0] - s_old[0], y = s[1] - s_old[1];
      const double r = mk * (delta - delta_old);
      if (delta_old >= delta || x * x + y * y > r * r) {
        popped = Leg{delta_old, {s_old[0], s_old[1]}, {0.0, 0.0}, 0.0};
        any_popped = true;
      } else {
        st.push(delta_old, s_old, c);
      }
    }
    // 2. Breakpoints at or beyond the new overlap leave contact.
    while (st.size > 1 && st.depth(st.size - 1) >= delta) {
      popped = st.top();
      st.resize(st.size - 1);
      any_popped = true;
    }
    // 3. Breakpoints outside the new Coulomb cone slip.
    auto outside = [&](int k) {
      const double x = s[0] - st.px(k), y = s[1] - st.py(k);
      const double r = mk * (delta - st.depth(k));
      return x * x + y * y > r * r;
    };
    while (st.size > 0 && outside(st.size - 1)) {
      popped = st.top();
      st.resize(st.size - 1);
      any_popped = true;
    }
    ModelOutput<double> out;
    out.sliding = false;
    if (st.size == 0) {  // full slip: every spring at the limit, slipping along the centre's trial displacement
      const double x = s[0] - popped.p[0], y = s[1] - popped.p[1];
      const double norm = std::sqrt(x * x + y * y);
      const double r = mk * delta;
      const double p0[2] = {s[0] - r * x / norm, s[1] - r * y / norm};
      st.resize(1);
      st.set(0, Leg{0.0, {p0[0], p0[1]}, {0.0, 0.0}, 0.0});
      out.sliding = true;
    } else if (any_popped) {  // partial slip: the cone generator from the crossing point to the apex
      const Leg inside = st.top();
      const double t = cone_crossing(inside, popped, delta, s, mk);
      const double depth = inside.depth + t * (popped.depth - inside.depth);
      if (depth > inside.depth) {
        const double pc[2] = {inside.p[0] + t * (popped.p[0] - inside.p[0]), inside.p[1] + t * (popped.p[1] - inside.p[1])};
        st.push(depth, pc, c);
      }
    }
    // 4. Keep S and Phi near zero (the energy is a difference of their moments).
    if (s[0] * s[0] + s[1] * s[1] > 256.0 * mk * mk * delta * delta) {
      const double shift[2] = {s[0], s[1]};
      for (int j = 0; j < st.size; ++j) {
        h.leg_position[2 * j] -= shift[0];
        h.leg_position[2 * j + 1] -= shift[1];
      }
      s[0] = s[1] = 0.0;
      st.integrate_from(0);
    }

    // 5. Force and energy from the integrals up to the apex.
    const Leg top = st.top();
    const double root_delta = std::sqrt(delta);
    const Segment last = segment(top.depth, delta, std::sqrt(top.depth), root_delta, top.p, s);
    const double i1[2] = {top.i1[0] + last.i1[0], top.i1[1] + last.i1[1]};
    const double i2 = top.i2 + last.i2;
    const double tx = -4.0 * c.effective_shear * sqrt_r * (2.0 * root_delta * s[0] - i1[0]);
    const double ty = -4.0 * c.effective_shear * sqrt_r * (2.0 * root_delta * s[1] - i1[1]);
    const double energy =
        2.0 * c.effective_shear * sqrt_r * (2.0 * root_delta * (s[0] * s[0] + s[1] * s[1]) - 2.0 * (s[0] * i1[0] + s[1] * i1[1]) + i2);

    // Friction work: the work the bodies did on the springs over the step (trapezoid, as
    // velocity Verlet applies the force) minus the change of their stored energy.
    const double work_in = -0.5 * ((t_old[0] + tx) * du[0] + (t_old[1] + ty) * du[1]);
    out.friction_work = work_in - (energy - energy_old);
    out.rescale_work = 0.0;

    const NormalLaw<double> law = normal(c, k);
    out.normal_force = law.force;
    out.normal_stiffness = law.stiffness;
    out.tangential_stiffness = law.tangential_stiffness;
    out.tangential_force = add(scale(tx, e1), scale(ty, e2));
    out.force = axpy(out.tangential_force, out.normal_force, n);

    h.tangential_force = out.tangential_force;
    h.frame_axis = e1;
    h.slip[0] = s[0];
    h.slip[1] = s[1];
    h.tangential_energy = energy;
    st.finish();
    return out;
  }

  /// No-slip tangential stiffness 8 G* sqrt(R* delta), N/m.
  [[nodiscard]] static double tangential_stiffness(const Constants& c, double overlap, double effective_radius) {
    return mindlin_stiffness(c.effective_shear, overlap, effective_radius);
  }
  [[nodiscard]] static Vec3 tangential_force(const History<double>& h) { return to_vec3(h.tangential_force); }

  /// Elastic energy: (8/15) E* sqrt(R*) delta^(5/2) + the springs' stored tangential energy, J.
  [[nodiscard]] static ElasticEnergy elastic_energy(const Constants& c, const History<double>& h, double overlap,
                                                    double effective_radius) {
    if (overlap <= 0.0) return {};
    const double a = std::sqrt(effective_radius * overlap);
    return {8.0 / 15.0 * c.effective_young * a * overlap * overlap, h.tangential_energy};
  }

  /// As hertz_mindlin (same normal law), s.
  [[nodiscard]] static double critical_time_step(const Constants& c, double min_radius, double min_mass, double density,
                                                 double max_overlap) {
    return hertz_critical_time_step(c.effective_young, c.shear_modulus, c.poisson_ratio, min_radius, min_mass, density,
                                    max_overlap);
  }
};

}  // namespace graintrace::contact
