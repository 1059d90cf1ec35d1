// The table of flexid's verbs: each adds its subcommand (options, --help) and says how to run it.
// A verb's work is also callable directly (for `flexid run`): apps/verb_<name>.h declares
// `struct <Name>Args` and `void run_<name>(const <Name>Args&)`.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace flexid::app {

struct Verb {
  CLI::App* command = nullptr;
  std::function<void()> run;  ///< throws InputError / library exceptions on bad input
};

Verb add_simulate(CLI::App& app);
Verb add_track(CLI::App& app);
Verb add_calibrate(CLI::App& app);
Verb add_identify(CLI::App& app);
Verb add_fit(CLI::App& app);
Verb add_synth(CLI::App& app);
Verb add_report(CLI::App& app);
Verb add_run(CLI::App& app);
Verb add_demo(CLI::App& app);
Verb add_batch(CLI::App& app);

}  // namespace flexid::app
