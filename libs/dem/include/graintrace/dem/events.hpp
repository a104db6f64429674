// Contact events for the contact journal: creation and extinction of contacts and crossings of
// the strong/weak threshold. The kernel collects them per step in contact order and hands them
// to one ContactObserver in a single call per step; when no observer is set the force loop is
// instantiated without any event code, so journalling costs nothing when off.
#pragma once
#include <graintrace/geom/vector.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace graintrace::dem {

enum class ContactEventKind : std::uint8_t {
  created,        ///< the pair started touching
  broken,         ///< the pair stopped touching (normal_force: the last touching value)
  became_strong,  ///< normal force rose above the strong threshold
  became_weak,    ///< normal force fell below the strong threshold
};

struct ContactEvent {
  ContactEventKind kind;   ///< what happened
  std::int64_t step;       ///< step at whose end it was observed
  double time;             ///< simulated time, s
  std::int64_t first_id;   ///< stable id of the first particle
  std::int64_t second_id;  ///< stable id of the second particle
  double normal_force;     ///< elastic normal force, N
  geom::Vec3 normal;       ///< contact normal, from first to second (last value for `broken`)
  std::int32_t first_sub = 0;   ///< member (sub-sphere) of the first particle (0 for spheres)
  std::int32_t second_sub = 0;  ///< member of the second particle
};

/// Receives the events of each step (in a fixed, thread-independent order).
class ContactObserver {
 public:
  virtual ~ContactObserver() = default;
  /// Called once per step that has events; `strong_threshold` is the force (N) this step's
  /// strong/weak crossings were judged against (strong: normal force above it).
  virtual void on_events(std::span<const ContactEvent> events, double strong_threshold) = 0;
};

/// An observer that keeps every event in memory (for tests and for the journal writer).
class ContactEventRecorder final : public ContactObserver {
 public:
  void on_events(std::span<const ContactEvent> events, double /*strong_threshold*/) override {
    events_.insert(events_.end(), events.begin(), events.end());
  }
  [[nodiscard]] const std::vector<ContactEvent>& events() const { return events_; }
  void clear() { events_.clear(); }

 private:
  std::vector<ContactEvent> events_;
};

}  // namespace graintrace::dem
