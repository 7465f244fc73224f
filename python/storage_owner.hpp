// Buffers that NumPy views may outlive their environment by: the storage
// lives in a capsule the views hold, so a view kept after close() or after
// its environment is gone reads stale numbers, never freed memory.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "engine/env/env_buffers.hpp"
#include "python/bindings.hpp"

namespace wire::python {

struct SharedStorage {
  std::shared_ptr<engine::EnvStorage> storage;
  py::capsule owner;

  SharedStorage(const engine::EnvShapes& shapes, int n_envs)
      : storage(std::make_shared<engine::EnvStorage>(shapes, n_envs)),
        owner(new std::shared_ptr<engine::EnvStorage>(storage),
              [](void* p) { delete static_cast<std::shared_ptr<engine::EnvStorage>*>(p); }) {}
  engine::EnvStorage& operator*() const { return *storage; }
  engine::EnvStorage* operator->() const { return storage.get(); }
};

// One call at a time: stepping releases the GIL, so a second Python thread
// could otherwise enter the same environment.
class BusyGuard {
 public:
  BusyGuard(std::atomic<bool>& busy, const char* what) : busy_(busy) {
    if (busy_.exchange(true)) throw BusyError(std::string(what) + ": called from two threads at once");
  }
  // Waits (the GIL let go) for the call in progress to end: close().
  struct Wait {};
  BusyGuard(std::atomic<bool>& busy, Wait) : busy_(busy) {
    py::gil_scoped_release unlocked;
    while (busy_.exchange(true)) std::this_thread::yield();
  }
  ~BusyGuard() { busy_.store(false); }
  BusyGuard(const BusyGuard&) = delete;
  BusyGuard& operator=(const BusyGuard&) = delete;

 private:
  std::atomic<bool>& busy_;
};

}  // namespace wire::python
