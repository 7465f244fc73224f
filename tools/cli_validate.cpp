// wire validate FILE...: check scenarios, print the sizes of G and G'.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "engine/layout/graph_io.hpp"
#include "engine/layout/layout.hpp"
#include "engine/scenario/scenario.hpp"
#include "tools/commands.hpp"

namespace wire::tools {

void add_validate(CLI::App& app, Action& action) {
  auto files = std::make_shared<std::vector<std::string>>();
  auto quiet = std::make_shared<bool>(false), strict = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("validate", "Check scenario files and print the sizes of G and G'");
  cmd->footer(
      "Checks syntax, keys, values, geometry and reachability. Prints one line per valid file (shelves,\n"
      "goods, |V| |E| of G, |V'| |E'| of G') and stops at the first invalid file with a located error\n"
      "(file:line:col: error: key: message) and exit status 1. What is legal but self-defeating (onsets or\n"
      "releases after the episode's end, incident types with nothing to strike, shelves responders cannot\n"
      "reach) is a warning (file:line:col: warning: key: message), exit 0; --strict makes it an error.\n"
      "Format: docs/scenario-format.md.");
  cmd->add_option("FILE", *files, "Scenario YAML files")->required();
  cmd->add_flag("-q,--quiet", *quiet, "Print nothing for valid files");
  cmd->add_flag("--strict", *strict, "Treat warnings (legal but self-defeating settings) as errors: exit 1");
  cmd->callback([&action, files, quiet, strict] {
    action = [files, quiet, strict] {
      for (const std::string& f : *files) {
        const engine::Scenario s = engine::load_scenario(f);
        const engine::Layout L = engine::derive_layout(s);
        if (print_input_warnings(s, L, *strict) > 0 && *strict) {
          std::fprintf(stderr, "%s: error: warnings are errors under --strict\n", engine::printable(f).c_str());
          return int(kBadInput);
        }
        const engine::LayoutSummary m = engine::summarise(s, L);
        if (!*quiet)
          std::printf("ok %s (%s): %d shelves, %d goods, G |V|=%d |E|=%d, G' |V'|=%d |E'|=%d\n", engine::printable(f).c_str(),
                      s.name.c_str(), m.shelves, m.goods, m.g_nodes, m.g_edges, m.gp_nodes, m.gp_edges);
      }
      return int(kOk);
    };
  });
}

}  // namespace wire::tools
