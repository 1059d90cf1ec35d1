// flexid batch DIR --out OUT [-j N] [--profile P]: every experiment folder under DIR through
// `flexid run`, by the Snakemake workflow installed with flexid (workflow/Snakefile), then
// OUT/summary.csv and OUT/summary.html (docs/batch.md).
#pragma once

#include <string>
#include <vector>

namespace flexid::app {

struct BatchArgs {
  std::string dir;      ///< one folder per experiment
  std::string out;      ///< OUT/NAME/ per experiment, OUT/summary.csv, OUT/summary.html
  int jobs = 1;         ///< experiments at a time (snakemake --cores, or --jobs with a profile)
  bool jobs_given = false;
  std::string profile;  ///< a Snakemake profile folder (e.g. workflow/profile/slurm), passed through
  bool dry_run = false; ///< snakemake -n: say what would run, run nothing
};

/// The statuses of summary.csv's rows.
struct BatchCounts {
  int ok = 0, untrusted = 0, failed = 0;
  std::vector<std::string> untrusted_names, failed_names;
};

/// snakemake: $FLEXID_SNAKEMAKE, else the one found when flexid was configured, else `snakemake` on
/// PATH. Throws InputError naming where it looked.
std::string find_snakemake();

/// The folder holding the Snakefile: $FLEXID_WORKFLOW, else PREFIX/share/flexid/workflow beside the
/// binary (an install), else the source tree's workflow/ (the build tree). Throws InputError.
std::string find_workflow();

/// The experiment folders of DIR (every folder not starting with '.', OUT excluded), sorted.
std::vector<std::string> experiment_folders(const std::string& dir, const std::string& out);

/// snakemake's command line (argv) for the batch.
std::vector<std::string> snakemake_command(const BatchArgs& a, const std::string& snakemake,
                                           const std::string& workflow, const std::string& flexid);

/// Counts summary.csv's statuses (RFC 4180: a quoted name may hold commas). Throws InputError.
BatchCounts read_summary_statuses(const std::string& csv_path);

/// Checks the input, runs snakemake, then an InputError (exit code 2) when an experiment failed, an
/// UntrustedResult (exit code 3) when none failed but one is untrusted.
void run_batch(const BatchArgs& a);

}  // namespace flexid::app
