// flexid batch: the verb checks its input, finds snakemake and the workflow, runs snakemake with this
// binary's own path and DIR/OUT as --config, and turns summary.csv's statuses into its exit code. The
// work per experiment (flexid run, its status file) and the summary are the workflow's
// (workflow/Snakefile, flexid_batch.py, batch_summary.py).
#include "verb_batch.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "input_error.h"
#include "option_checks.h"
#include "verbs.h"

#ifndef FLEXID_SOURCE_DIR
#define FLEXID_SOURCE_DIR ""
#endif
#ifndef FLEXID_SNAKEMAKE
#define FLEXID_SNAKEMAKE ""
#endif

namespace flexid::app {

namespace fs = std::filesystem;

namespace {

bool executable(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

fs::path absolute_normal(const std::string& p) {
  std::error_code ec;
  fs::path a = fs::absolute(p, ec);
  return (ec ? fs::path(p) : a).lexically_normal();
}

// Runs argv (no shell) with its stdout sent to our stderr (stdout carries only a verb's output);
// returns its exit code, 128 + N when killed by signal N, -1 when it could not be started.
int run_process(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& s : argv) args.push_back(const_cast<char*>(s.c_str()));
  args.push_back(nullptr);
  std::cout.flush();
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::dup2(STDERR_FILENO, STDOUT_FILENO);
    ::execv(args[0], args.data());
    std::_Exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

// One CSV record's first two cells (RFC 4180 quoting); false at the end of the input.
bool first_two_cells(std::istream& in, std::string* name, std::string* status) {
  std::string cells[2];
  int cell = 0;
  bool quoted = false, any = false;
  char c;
  while (in.get(c)) {
    any = true;
    if (quoted) {
      if (c == '"') {
        if (in.peek() == '"') {
          in.get(c);
          if (cell < 2) cells[cell] += '"';
        } else {
          quoted = false;
        }
      } else if (cell < 2) {
        cells[cell] += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      ++cell;
    } else if (c == '\n') {
      break;
    } else if (c != '\r' && cell < 2) {
      cells[cell] += c;
    }
  }
  *name = cells[0];
  *status = cells[1];
  return any;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

std::string find_snakemake() {
  if (const char* env = std::getenv("FLEXID_SNAKEMAKE"); env && *env) {
    if (!executable(env)) throw InputError(env, "FLEXID_SNAKEMAKE is not an executable snakemake");
    return env;
  }
  if (*FLEXID_SNAKEMAKE && executable(FLEXID_SNAKEMAKE)) return FLEXID_SNAKEMAKE;
  if (const char* path = std::getenv("PATH")) {
    std::stringstream ss(path);
    std::string d;
    while (std::getline(ss, d, ':'))
      if (!d.empty() && executable(fs::path(d) / "snakemake")) return (fs::path(d) / "snakemake").string();
  }
  throw InputError("snakemake", std::string("not found (looked for ") + (*FLEXID_SNAKEMAKE ? FLEXID_SNAKEMAKE : "snakemake") +
                                    " and on PATH; install Debian's: apt-get install snakemake, or set FLEXID_SNAKEMAKE)");
}

std::string find_workflow() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("FLEXID_WORKFLOW"); env && *env) {
    if (!fs::is_regular_file(fs::path(env) / "Snakefile"))
      throw InputError(env, "FLEXID_WORKFLOW holds no Snakefile");
    return absolute_normal(env).string();
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share" / "flexid" / "workflow");
  if (*FLEXID_SOURCE_DIR) candidates.push_back(fs::path(FLEXID_SOURCE_DIR) / "workflow");
  std::string looked;
  for (const fs::path& c : candidates) {
    if (fs::is_regular_file(c / "Snakefile")) return c.string();
    looked += (looked.empty() ? "" : ", ") + c.string();
  }
  throw InputError("Snakefile", "flexid's batch workflow is not found (looked in " + looked + "; set FLEXID_WORKFLOW)");
}

std::vector<std::string> experiment_folders(const std::string& dir, const std::string& out) {
  std::vector<std::string> names;
  std::error_code ec;
  const fs::path out_real = fs::weakly_canonical(out, ec);
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name[0] == '.' || !e.is_directory(ec)) continue;
    std::error_code ec2;
    if (fs::weakly_canonical(e.path(), ec2) == out_real) continue;
    names.push_back(name);
  }
  if (ec) throw InputError(dir, "cannot list the folder: " + ec.message());
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> snakemake_command(const BatchArgs& a, const std::string& snakemake,
                                           const std::string& workflow, const std::string& flexid) {
  const std::string out = absolute_normal(a.out).string();
  std::vector<std::string> cmd = {snakemake, "--snakefile", (fs::path(workflow) / "Snakefile").string(),
                                  "--directory", out, "--keep-going", "--rerun-incomplete"};
  if (!a.profile.empty()) {
    cmd.insert(cmd.end(), {"--profile", absolute_normal(a.profile).string()});
    if (a.jobs_given) cmd.insert(cmd.end(), {"--jobs", std::to_string(a.jobs)});
  } else {
    cmd.insert(cmd.end(), {"--cores", std::to_string(a.jobs)});
  }
  if (a.dry_run) cmd.push_back("--dry-run");
  cmd.insert(cmd.end(), {"--config", "flexid=" + flexid, "dir=" + absolute_normal(a.dir).string(), "out=" + out});
  return cmd;
}

BatchCounts read_summary_statuses(const std::string& csv_path) {
  std::ifstream in(csv_path);
  if (!in) throw InputError(csv_path, "the workflow wrote no summary");
  BatchCounts n;
  std::string name, status;
  first_two_cells(in, &name, &status);  // the header
  while (first_two_cells(in, &name, &status)) {
    if (name.empty() && status.empty()) continue;
    if (status == "ok") {
      ++n.ok;
    } else if (status == "untrusted") {
      ++n.untrusted;
      n.untrusted_names.push_back(name);
    } else {
      ++n.failed;
      n.failed_names.push_back(name);
    }
  }
  return n;
}

void run_batch(const BatchArgs& a) {
  if (!fs::is_directory(a.dir)) throw InputError(a.dir, "no such folder (DIR: one folder per experiment)");
  if (absolute_normal(a.dir) == absolute_normal(a.out))
    throw InputError(a.out, "OUT must not be DIR itself (a folder inside DIR is fine)");
  const std::vector<std::string> names = experiment_folders(a.dir, a.out);
  if (names.empty())
    throw InputError(a.dir, "holds no experiment folder (one folder per experiment: footage, experiment.yaml, calibration.yaml)");
  if (!a.profile.empty() && !fs::is_regular_file(fs::path(a.profile) / "config.yaml"))
    throw InputError(a.profile, "not a Snakemake profile (no config.yaml in it)");
  const std::string snakemake = find_snakemake(), workflow = find_workflow();
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError("/proc/self/exe", "cannot find flexid's own path: " + ec.message());
  fs::create_directories(a.out, ec);
  if (!fs::is_directory(a.out)) throw InputError(a.out, "cannot create the output folder: " + ec.message());

  std::cerr << "flexid batch: " << names.size() << " experiment(s) in " << a.dir << " through " << snakemake
            << std::endl;
  const int code = run_process(snakemake_command(a, snakemake, workflow, exe.string()));
  if (code != 0)
    throw InputError(snakemake, "the workflow ended with exit code " + std::to_string(code) + " (its log: " +
                                    (fs::path(a.out) / ".snakemake" / "log").string() +
                                    "; after an interrupted batch, `snakemake --unlock` with the same arguments)");
  if (a.dry_run) return;
  const std::string csv = (fs::path(a.out) / "summary.csv").string();
  const BatchCounts n = read_summary_statuses(csv);
  std::cerr << "flexid batch: " << (n.ok + n.untrusted + n.failed) << " experiment(s): " << n.ok << " ok, "
            << n.untrusted << " untrusted, " << n.failed << " failed; " << csv << ", "
            << (fs::path(a.out) / "summary.html").string() << std::endl;
  if (n.failed > 0)
    throw InputError(csv, std::to_string(n.failed) + " experiment(s) failed: " + joined(n.failed_names) +
                              " (summary.csv's message says why)");
  if (n.untrusted > 0)
    throw UntrustedResult(std::to_string(n.untrusted) + " experiment(s) untrusted: " + joined(n.untrusted_names));
}

Verb add_batch(CLI::App& app) {
  auto a = std::make_shared<BatchArgs>();
  CLI::App* cmd = app.add_subcommand("batch", "Every experiment folder under DIR through `run` (Snakemake); OUT/summary.csv");
  cmd->add_option("dir", a->dir, "DIR: one folder per experiment (footage, experiment.yaml, calibration.yaml, fps)")
      ->required();
  cmd->add_option("--out", a->out, "OUT: a run folder per experiment, summary.csv, summary.html")->required();
  CLI::Option* jobs = cmd->add_option("-j,--jobs", a->jobs, "experiments at a time (snakemake --cores; --jobs with --profile)")
                          ->check(check::whole_in(1, 1024));
  cmd->add_option("--profile", a->profile, "a Snakemake profile folder, e.g. the shipped workflow/profile/slurm");
  cmd->add_flag("-n,--dry-run", a->dry_run, "say what would run (snakemake --dry-run), run nothing");
  return {cmd, [a, jobs] {
            a->jobs_given = jobs->count() > 0;
            run_batch(*a);
          }};
}

}  // namespace flexid::app
