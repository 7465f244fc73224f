// -s,--seed for every subcommand that runs episodes.
#include "engine/base/number_text.hpp"
#include "tools/commands.hpp"

namespace wire::tools {

CLI::Option* add_seed_option(CLI::App* cmd, uint64_t& seed, bool& given, const std::string& what, const std::string& default_is) {
  return cmd
      ->add_option_function<std::string>(
          "-s,--seed",
          [&seed, &given](const std::string& text) {
            switch (engine::parse_u64(text, seed)) {
              case engine::U64Text::ok: given = true; return;
              case engine::U64Text::too_large: throw CLI::ValidationError("--seed", "must be below 2^64, got " + text);
              case engine::U64Text::not_a_number:
                throw CLI::ValidationError("--seed", "expected a whole number from 0 to 18446744073709551615, got '" + text + "'");
            }
          },
          what + ", 0 to 2^64 - 1 (default: " + default_is + ")")
      ->type_name("UINT");
}

}  // namespace wire::tools
