// The `wire` subcommands: each registers itself on the app and runs one user job.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <string>

#include "engine/layout/layout.hpp"
#include "engine/scenario/scenario.hpp"

namespace wire::tools {

// Exit statuses shared by every subcommand.
enum Exit : int { kOk = 0, kBadInput = 1, kUsage = 2, kOutputFailed = 3, kInternal = 4, kInterrupted = 130 };

// A subcommand's work; returns an exit status. Errors thrown out of it are
// turned into messages and statuses by run_guarded().
using Action = std::function<int()>;

void add_validate(CLI::App& app, Action& action);
void add_graph(CLI::App& app, Action& action);
void add_simulate(CLI::App& app, Action& action);
void add_logs(CLI::App& app, Action& action);
void add_render(CLI::App& app, Action& action);
void add_bench(CLI::App& app, Action& action);
void add_train(CLI::App& app, Action& action);
void add_eval(CLI::App& app, Action& action);
void add_constraints(CLI::App& app, Action& action);

// -s,--seed into `seed` (and `given`): a whole number below 2^64 by the
// scenario's own rule; "-5" or 2^64 is a usage error, never a wrapped seed.
CLI::Option* add_seed_option(CLI::App* cmd, uint64_t& seed, bool& given, const std::string& what,
                             const std::string& default_is = "the scenario's");

// Prints a scenario's and its layout's warnings to stderr
// (file:line:col: warning: key: message; `as_errors`: "error" instead, for
// validate --strict); returns how many.
int print_input_warnings(const engine::Scenario& s, const engine::Layout& L, bool as_errors = false);

// Runs an action, printing InputError / OutputError / other failures as one
// clean message each.
int run_guarded(const Action& action);

std::string version_text();

}  // namespace wire::tools
