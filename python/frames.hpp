// Off-screen frames of a simulation as RGB arrays: what ParallelEnv.render()
// returns. wire's own renderer (OSMesa), one GL context per FrameRenderer.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "engine/sim/model.hpp"
#include "engine/sim/simulation.hpp"

namespace wire::python {

// `camera` ("top", "iso" or "follow:N") checked against the scenario;
// throws std::invalid_argument saying what is accepted.
void check_camera(const engine::Model& model, const std::string& camera);

class FrameRenderer {
 public:
  // camera: "top", "iso" or "follow:N"; throws std::invalid_argument for a bad
  // one, render::RenderError when no context can be made.
  FrameRenderer(engine::ModelPtr model, int width, int height, const std::string& camera);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  int width() const;
  int height() const;
  // The simulation's state into rgb: height x width x 3 bytes, top row first.
  void draw(const engine::Simulation& sim, uint8_t* rgb);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wire::python
