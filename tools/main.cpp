// wire — Warehouse Incident Response Engine: the command line.
#include <malloc.h>

#include <cstdio>

#include "tools/commands.hpp"

int main(int argc, char** argv) {
  using namespace wire::tools;
  // LibTorch's pattern of large short-lived buffers page-faults under glibc's
  // default thresholds (33 ms vs 15 ms per MADDPG update here): keep them.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  CLI::App app{"wire — Warehouse Incident Response Engine: simulate unmanned-warehouse operations and\n"
               "incidents under Bullet physics, derive operation graphs, and train response agents.\n"
               "Scenario format: docs/scenario-format.md.",
               "wire"};
  app.set_version_flag("--version", version_text, "Print version, libraries and the BLAS in use");
  app.require_subcommand(1);
  app.fallthrough();
  Action action;
  add_validate(app, action);
  add_graph(app, action);
  add_simulate(app, action);
  add_logs(app, action);
  add_render(app, action);
  add_bench(app, action);
  add_train(app, action);
  add_eval(app, action);
  add_constraints(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kUsage;
  }
  return run_guarded(action);
}
