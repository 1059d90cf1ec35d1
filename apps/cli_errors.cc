#include "cli_errors.h"

#include <cctype>

#include "edit_distance.h"

namespace flexid::app {

namespace {

// "--fps", "-o", "--out=x" (not "-0.5", a negative number, nor "--", the end of options).
bool looks_like_option(const std::string& arg) {
  if (arg.size() < 2 || arg[0] != '-' || arg == "--") return false;
  return arg[1] == '-' || std::isalpha(static_cast<unsigned char>(arg[1]));
}

// Every name of every named option of `cmd`, dashes included, and the options as the help shows them.
void option_names(const CLI::App& cmd, std::vector<std::string>* names, std::vector<std::string>* shown) {
  for (const CLI::Option* o : cmd.get_options()) {
    std::vector<std::string> these;
    for (const std::string& s : o->get_snames()) these.push_back("-" + s);
    for (const std::string& l : o->get_lnames()) these.push_back("--" + l);
    if (these.empty()) continue;  // a positional argument
    names->insert(names->end(), these.begin(), these.end());
    shown->push_back(join_names(these, "/"));
  }
}

// The first argument of `cmd` that looks like an option and is none of its options, or "".
std::string unknown_option(const CLI::App& cmd, const std::vector<std::string>& names) {
  for (const std::string& arg : cmd.remaining()) {
    if (!looks_like_option(arg)) continue;
    const std::string name = arg.substr(0, arg.find('='));
    bool known = false;
    for (const std::string& n : names) known |= n == name;
    if (!known) return name;
  }
  return "";
}

}  // namespace

std::string unknown_verb_line(const std::string& word, const std::vector<std::string>& verbs) {
  const std::string near = nearest_name(word, verbs);
  return "flexid: unknown verb '" + word + "' (" + (near.empty() ? "" : "did you mean '" + near + "'? ") +
         "verbs: " + join_names(verbs, " ") + ")";
}

std::string parse_error_line(const CLI::App& app, const CLI::ParseError& e) {
  const CLI::App* verb = nullptr;
  for (const CLI::App* s : app.get_subcommands()) verb = s;
  const CLI::App& cmd = verb ? *verb : app;
  const std::string who = verb ? "flexid " + verb->get_name() : "flexid";
  std::vector<std::string> names, shown;
  option_names(cmd, &names, &shown);
  const std::string unknown = unknown_option(cmd, names);
  if (!unknown.empty()) {
    const std::string near = nearest_name(unknown, names);
    return who + ": unknown option '" + unknown + "' (" +
           (near.empty() ? "options: " + join_names(shown) : "did you mean '" + near + "'?") + ")";
  }
  if (dynamic_cast<const CLI::ValidationError*>(&e)) return who + ": " + e.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    std::vector<std::string> quoted;
    for (const std::string& arg : cmd.remaining()) quoted.push_back("'" + arg + "'");
    if (!quoted.empty())
      return who + ": unexpected argument" + (quoted.size() > 1 ? "s " : " ") + join_names(quoted, " ") + " (see " +
             who + " --help)";
  }
  return who + ": " + e.what() + " (see " + who + " --help)";
}

}  // namespace flexid::app
