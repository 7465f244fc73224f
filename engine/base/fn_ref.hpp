// A non-owning reference to a callable, for filters passed down a call:
// unlike std::function it never allocates. The callable must outlive the call.
#pragma once

#include <type_traits>
#include <utility>

namespace wire::engine {

template <class Sig>
class FnRef;

template <class R, class... A>
class FnRef<R(A...)> {
 public:
  FnRef() = default;
  FnRef(std::nullptr_t) {}
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, FnRef>>>
  FnRef(F&& f) : obj_(const_cast<void*>(static_cast<const void*>(&f))), call_([](void* o, A... a) -> R {
                   return (*static_cast<std::remove_reference_t<F>*>(o))(std::forward<A>(a)...);
                 }) {}
  explicit operator bool() const { return call_ != nullptr; }
  R operator()(A... a) const { return call_(obj_, std::forward<A>(a)...); }

 private:
  void* obj_ = nullptr;
  R (*call_)(void*, A...) = nullptr;
};

}  // namespace wire::engine
