// The PNG copies of the figures: one gnuplot script (pngcairo) and the data files it plots, left in
// figures/ beside the PNGs so that a figure can be restyled for a paper.
#pragma once

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace flexid::app::report {

class Gnuplot {
 public:
  explicit Gnuplot(std::filesystem::path dir) : dir_(std::move(dir)) {}

  /// Writes dir/name: one row per index, the columns separated by a space, NaN where not finite.
  void write_data(const std::string& name, const std::vector<std::vector<double>>& columns) const;

  /// One PNG, dir/png: `commands` after a reset and the common settings (grid, key top right), on a
  /// `width` x `height` pixel canvas. Every plot starts afresh: none depends on another. A NaN in the
  /// data is undefined: lines break there (a lost frame is not bridged).
  void plot(const std::string& png, const std::string& commands, int width = 1000, int height = 640);

  /// Writes dir/figures.gp and, when there is something to plot, runs gnuplot there. The PNGs it
  /// made are appended to `pngs`; a missing gnuplot or a failure is appended to `notes`.
  void run(std::vector<std::string>* pngs, std::vector<std::string>* notes) const;

 private:
  std::filesystem::path dir_;
  std::ostringstream script_;
  std::vector<std::string> pngs_;
};

}  // namespace flexid::app::report
