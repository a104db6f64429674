// Head-on elastic impact of two equal spheres through the full kernel, against Hertz impact
// theory (Johnson 1985, §11.4, eqs. 11.23-11.24): maximum compression
// delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) and contact duration t_c = 2.943 delta_max / v
// (v the approach speed), both within 1 %; total energy (kinetic + Hertz elastic) conserved
// within 0.1 % without damping. Also: one `created` and one `broken` contact event.
#include "support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace graintrace::dem;
using namespace graintrace::dem::testing;

TEST(Impact, HeadOnHertzContactTimeAndMaxOverlapJohnson1pct_EnergyConserved0p1pct) {
  const double r = k_radius;
  const double v = 0.1;  // approach speed, m/s
  const double side = 20.0 * r;
  const double gap = 2e-4 * r;
  const Vec3 centre(0.5 * side, 0.5 * side, 0.5 * side);
  System s = two_spheres(geom::PeriodicCell::box(side, side, side), centre - Vec3(r + 0.5 * gap, 0, 0),
                         centre + Vec3(r + 0.5 * gap, 0, 0));
  s.particles.velocity[0] = Vec3(0.5 * v, 0, 0);
  s.particles.velocity[1] = Vec3(-0.5 * v, 0, 0);

  const auto c = graintrace::contact::HertzMindlinModel::prepare(s.law);
  const double m_eff = 0.5 * s.particles.mass[0];
  const double r_eff = 0.5 * r;
  const double delta_max = std::pow(15.0 * m_eff * v * v / (16.0 * c.effective_young * std::sqrt(r_eff)), 0.4);
  const double t_contact = 2.943 * delta_max / v;

  Simulation sim(s, single_thread());
  sim.set_time_step(t_contact / 2000.0);
  ContactEventRecorder recorder;
  sim.set_observer(&recorder);
  sim.refresh();

  const double e0 = sim.kinetic_energy();
  double max_energy_error = 0.0;
  double previous_overlap = -1.0;
  double start = -1.0;
  double end = -1.0;
  double measured_max = 0.0;
  const double dt = sim.time_step();
  for (int k = 0; k < 6000 && end < 0.0; ++k) {
    sim.step(1);
    const std::size_t a = row_of(s, 0);
    const std::size_t b = row_of(s, 1);
    const double overlap = 2.0 * r - s.cell.minimum_image(s.particles.position[a], s.particles.position[b]).separation.norm();
    if (previous_overlap <= 0.0 && overlap > 0.0) start = s.time - dt * overlap / (overlap - previous_overlap);
    if (previous_overlap > 0.0 && overlap <= 0.0) end = s.time - dt * overlap / (overlap - previous_overlap);
    measured_max = std::max(measured_max, overlap);
    previous_overlap = overlap;
    const double energy = sim.kinetic_energy() + elastic_energy(s).normal;
    max_energy_error = std::max(max_energy_error, std::abs(energy - e0) / e0);
  }
  ASSERT_GT(start, 0.0);
  ASSERT_GT(end, start);
  EXPECT_NEAR(measured_max, delta_max, 0.01 * delta_max) << "delta_max vs Hertz (Johnson 1985)";
  EXPECT_NEAR(end - start, t_contact, 0.01 * t_contact) << "t_c vs 2.943 delta_max / v (Johnson 1985)";
  EXPECT_LT(max_energy_error, 1e-3) << "energy drift over the impact";
  std::printf("impact: delta_max %.6e (Hertz %.6e, %.3e rel), t_c %.6e (Hertz %.6e, %.3e rel), max energy error %.2e\n",
              measured_max, delta_max, measured_max / delta_max - 1.0, end - start, t_contact,
              (end - start) / t_contact - 1.0, max_energy_error);
  // Rebound speed equals approach speed (elastic).
  const double rebound = (s.particles.velocity[row_of(s, 1)] - s.particles.velocity[row_of(s, 0)]).x();
  EXPECT_NEAR(rebound, v, 1e-3 * v);
  int created = 0;
  int broken = 0;
  for (const ContactEvent& e : recorder.events()) {
    created += e.kind == ContactEventKind::created;
    broken += e.kind == ContactEventKind::broken;
  }
  EXPECT_EQ(created, 1);
  EXPECT_EQ(broken, 1);
}
