#include "engine/sim/model.hpp"

#include <utility>

namespace wire::engine {

Model::Model(Token, Scenario s, Layout L) : scenario(std::move(s)), layout(std::move(L)), context(scenario, layout) {}

ModelPtr Model::make(Scenario s, Layout L) { return std::make_shared<const Model>(Token{}, std::move(s), std::move(L)); }

ModelPtr Model::make(Scenario s) {
  Layout L = derive_layout(s);
  return make(std::move(s), std::move(L));
}

ModelPtr Model::load(const std::string& path) { return make(load_scenario(path)); }

}  // namespace wire::engine
