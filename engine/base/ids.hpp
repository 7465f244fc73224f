// Ids as distinct types (Box2D's b2BodyId): a node id is not an edge id, an
// AGV id or a body id, so mixing them does not compile. Each has one "none"
// (the default value). IdVec is a vector indexed by its own id type (and by
// plain positions, for loops over all of it).
#pragma once

#include <compare>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <ostream>
#include <type_traits>
#include <vector>

namespace wire::engine {

template <class Tag>
class Id {
 public:
  constexpr Id() = default;  // none
  template <class I, std::enable_if_t<std::is_integral_v<I>, int> = 0>
  constexpr explicit Id(I v) : v_(static_cast<int32_t>(v)) {}

  constexpr int32_t value() const { return v_; }
  constexpr size_t index() const { return static_cast<size_t>(v_); }
  constexpr bool valid() const { return v_ >= 0; }
  friend constexpr bool operator==(Id, Id) = default;
  friend constexpr auto operator<=>(Id, Id) = default;

 private:
  int32_t v_ = -1;
};

using NodeId = Id<struct NodeTag>;          // a node of G'
using EdgeId = Id<struct EdgeTag>;          // an edge of G'
using BodyId = Id<struct BodyTag>;          // a body of the physics world
using AgvId = Id<struct AgvTag>;            // an AGV of the fleet
using ResponderId = Id<struct ResponderTag>;  // a responder (an agent)
using TaskId = Id<struct TaskTag>;          // an operation
using IncidentId = Id<struct IncidentTag>;  // an incident of the episode

// The none of whichever id it meets: `a.task == kNone`, `holder = kNone`.
struct NoneId {
  template <class Tag>
  constexpr operator Id<Tag>() const { return Id<Tag>(); }
};
inline constexpr NoneId kNone{};

inline constexpr NodeId kNoNode{};
inline constexpr EdgeId kNoEdge{};
inline constexpr BodyId kNoBody{};
inline constexpr AgvId kNoAgv{};
inline constexpr ResponderId kNoResponder{};
inline constexpr TaskId kNoTask{};
inline constexpr IncidentId kNoIncident{};

template <class Tag>
std::ostream& operator<<(std::ostream& o, Id<Tag> id) {
  return o << id.value();
}

template <class I, class T>
class IdVec : public std::vector<T> {
  using Base = std::vector<T>;

 public:
  using Base::Base;
  using Base::operator[];
  T& operator[](I id) { return Base::operator[](id.index()); }
  const T& operator[](I id) const { return Base::operator[](id.index()); }
  I id_of(size_t k) const { return I(k); }
};

}  // namespace wire::engine

template <class Tag>
struct std::hash<wire::engine::Id<Tag>> {
  size_t operator()(wire::engine::Id<Tag> id) const noexcept { return std::hash<int32_t>()(id.value()); }
};
