// flexid: one binary, a table of subcommands (COLMAP-style). Bad input ends in a one-line error
// on stderr and exit code 2 (a command-line mistake: apps/cli_errors.h); no output file is left
// half-written (apps/atomic_file.h), not even on SIGINT/SIGTERM (exit 130/143, apps/interrupt.h).
// A result that is written but cannot be trusted ends in a one-line reason and exit code 3.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_errors.h"
#include "input_error.h"
#include "interrupt.h"
#include "verbs.h"

namespace {
std::string one_line(std::string msg) {
  for (char& c : msg)
    if (c == '\n') c = ' ';
  return msg;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace flexid::app;
  install_interrupt_handlers();
  CLI::App app{"flexid: high-speed footage of a flexible structure to validated material and damping parameters"};
  app.require_subcommand(1);
  app.fallthrough(false);
  std::vector<Verb> verbs = {
      add_simulate(app),
      add_track(app),
      add_calibrate(app),
      add_identify(app),
      add_fit(app),
      add_synth(app),
      add_report(app),
      add_run(app),
      add_demo(app),
      add_batch(app),
  };
  std::string verb_name = "flexid";
  if (argc > 1 && argv[1][0] != '-') {
    // An unknown verb is an error even with --help after it (CLI11 would print the main help).
    bool known = false;
    std::vector<std::string> names;
    for (const Verb& v : verbs) {
      known |= v.command->get_name() == argv[1];
      names.push_back(v.command->get_name());
    }
    if (!known) {
      std::cerr << unknown_verb_line(argv[1], names) << std::endl;
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
    for (const Verb& v : verbs) {
      if (v.command->parsed()) {
        verb_name = "flexid " + v.command->get_name();
        v.run();
      }
    }
    return 0;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const UntrustedResult& e) {
    std::cerr << verb_name << ": untrusted result: " << one_line(e.what()) << std::endl;
    return 3;
  } catch (const CLI::ParseError& e) {
    std::cerr << parse_error_line(app, e) << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << verb_name << ": error: " << one_line(e.what()) << std::endl;
    return 2;
  }
}
