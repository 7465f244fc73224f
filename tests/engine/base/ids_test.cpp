// Ids are distinct types: mixing them does not compile; each has one none.
#include "engine/base/ids.hpp"

#include <gtest/gtest.h>

#include <type_traits>

namespace wire::engine {
namespace {

template <class V, class I>
concept Indexable = requires(V v, I i) { v[i]; };
template <class A, class B>
concept Comparable = requires(A a, B b) { a == b; };

// What must not compile, checked at compile time.
static_assert(!std::is_convertible_v<NodeId, EdgeId>);
static_assert(!std::is_convertible_v<NodeId, AgvId>);
static_assert(!std::is_convertible_v<AgvId, ResponderId>);
static_assert(!std::is_convertible_v<BodyId, IncidentId>);
static_assert(!std::is_convertible_v<int, NodeId>, "a plain int is no id: say NodeId(k)");
static_assert(!std::is_convertible_v<NodeId, int>);
static_assert(!std::is_assignable_v<NodeId&, AgvId>);
static_assert(!Comparable<NodeId, AgvId>);
static_assert(!Comparable<NodeId, int>);
static_assert(Indexable<IdVec<NodeId, double>, NodeId>);
static_assert(Indexable<IdVec<NodeId, double>, size_t>, "positions, for loops over all of it");
static_assert(!Indexable<IdVec<NodeId, double>, EdgeId>);
static_assert(!Indexable<IdVec<NodeId, double>, AgvId>);
static_assert(std::is_trivially_copyable_v<NodeId> && sizeof(NodeId) == 4);

TEST(Ids, OneNoneEach) {
  EXPECT_FALSE(NodeId().valid());
  EXPECT_EQ(NodeId(), kNoNode);
  EXPECT_EQ(AgvId(), kNoAgv);
  const AgvId none = kNone;
  EXPECT_EQ(none, kNoAgv);
  EXPECT_TRUE(NodeId(0).valid());
  EXPECT_EQ(NodeId(7).index(), 7u);
  EXPECT_LT(NodeId(2), NodeId(3));
}

TEST(Ids, IdVecIndexesByItsId) {
  IdVec<EdgeId, int> v(3, 0);
  v[EdgeId(1)] = 5;
  EXPECT_EQ(v[1], 5);
  EXPECT_EQ(v.id_of(2), EdgeId(2));
}

}  // namespace
}  // namespace wire::engine
