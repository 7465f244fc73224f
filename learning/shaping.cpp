#include "learning/shaping.hpp"

namespace wire::learning {

void shape_rewards(const MultiEnv& env, double weight, double gamma, const engine::VecBuffers& vb,
                   const std::vector<engine::StepInfo>& infos, std::vector<float>& phi) {
  const auto& sh = env.shapes();
  std::vector<float> next(sh.envs), final_phi(sh.envs);
  env.potentials(vb.obs.vector, next);  // where an episode ended: the next one's first observation
  env.potentials(vb.final_obs.vector, final_phi);
  for (int e = 0; e < sh.envs; ++e) {
    const double after = infos[e].terminated ? 0.0 : infos[e].done() ? final_phi[e] : next[e];
    const float bonus = static_cast<float>(weight * (gamma * after - phi[e]));
    for (int i = 0; i < sh.agents; ++i) vb.out.reward[static_cast<size_t>(e) * sh.agents + i] += bonus;
  }
  phi.swap(next);
}

}  // namespace wire::learning
