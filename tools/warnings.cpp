// Warnings about a user's scenario, printed the one way every subcommand does.
#include <cstdio>

#include "tools/commands.hpp"

namespace wire::tools {

int print_input_warnings(const engine::Scenario& s, const engine::Layout& L, bool as_errors) {
  int n = 0;
  for (const auto* list : {&s.warnings, &L.warnings})
    for (const engine::InputWarning& w : *list) {
      std::fprintf(stderr, "%s\n", engine::printable(engine::to_string(w, as_errors)).c_str());
      ++n;
    }
  return n;
}

}  // namespace wire::tools
