// flexid: one binary, a table of subcommands (COLMAP-style). Bad input ends in a one-line error
// on stderr and exit code 2 (a command-line mistake: apps/cli_errors.h); no output file is left
// half-written (apps/atomic_file.h).
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli_errors.h"
#include "input_error.h"
#include "verbs.h"

int main(int argc, char** argv) {
  using namespace flexid::app;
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
  } catch (const CLI::ParseError& e) {
    std::cerr << parse_error_line(app, e) << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::string msg = e.what();
    for (char& c : msg)
      if (c == '\n') c = ' ';
    std::cerr << verb_name << ": error: " << msg << std::endl;
    return 2;
  }
}
