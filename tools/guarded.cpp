#include <cstdio>
#include <exception>

#include "engine/base/error.hpp"
#include "engine/base/output_file.hpp"
#include "learning/checkpoint.hpp"
#include "render/gl_context.hpp"
#include "tools/commands.hpp"
#include "tools/progress.hpp"

namespace wire::tools {

int run_guarded(const Action& action) {
  try {
    return action();
  } catch (const engine::InputError& e) {
    // The file's name, key and message may carry what its author typed: printed safe.
    std::fprintf(stderr, "%s: error: %s%s\n", engine::printable(engine::to_string(e.loc())).c_str(),
                 e.key().empty() ? "" : engine::printable(e.key() + ": ").c_str(), engine::printable(e.message()).c_str());
    return kBadInput;
  } catch (const engine::OutputError& e) {
    std::fprintf(stderr, "wire: error: %s\n", engine::printable(e.what()).c_str());
    return kOutputFailed;
  } catch (const learning::CheckpointError& e) {
    std::fprintf(stderr, "wire: error: %s\n", engine::printable(e.what()).c_str());
    return kBadInput;
  } catch (const render::RenderError& e) {
    std::fprintf(stderr, "wire: error: %s\n", e.what());
    return kBadInput;
  } catch (const Interrupted&) {
    std::fprintf(stderr, "wire: interrupted; what was finished is written\n");
    return kInterrupted;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "wire: error: out of memory\n");
    return kInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wire: internal error: %s\n", e.what());
    return kInternal;
  }
}

}  // namespace wire::tools
