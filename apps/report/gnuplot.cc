#include "report/gnuplot.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "atomic_file.h"

namespace flexid::app::report {

namespace fs = std::filesystem;

namespace {
std::string shell_quote(const std::string& p) {
  std::string q = "'";
  for (char c : p) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

void Gnuplot::write_data(const std::string& name, const std::vector<std::vector<double>>& cols) const {
  std::ostringstream o;
  const size_t n = cols.empty() ? 0 : cols[0].size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t c = 0; c < cols.size(); ++c) {
      const double v = i < cols[c].size() ? cols[c][i] : NAN;
      if (c) o << ' ';
      if (std::isfinite(v))
        o << v;
      else
        o << "NaN";
    }
    o << '\n';
  }
  write_file_atomically((dir_ / name).string(), o.str());
}

void Gnuplot::plot(const std::string& png, const std::string& commands, int width, int height) {
  script_ << "reset\nset terminal pngcairo size " << width << "," << height
          << " font 'DejaVu Sans,11' linewidth 1.2\nset output '" << png
          << "'\nset grid\nset key top right\n"
          << commands << (commands.empty() || commands.back() == '\n' ? "" : "\n") << "unset output\n";
  pngs_.push_back(png);
}

void Gnuplot::run(std::vector<std::string>* pngs, std::vector<std::string>* notes) const {
  write_file_atomically((dir_ / "figures.gp").string(), script_.str());
  if (pngs_.empty()) return;
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    notes->push_back("PNG figures: gnuplot is not installed (scripts/setup.sh installs gnuplot-nox); the data "
                     "and script are in figures/");
    return;
  }
  const std::string cmd = "cd " + shell_quote(dir_.string()) + " && gnuplot figures.gp > gnuplot.log 2>&1";
  if (std::system(cmd.c_str()) != 0) notes->push_back("PNG figures: gnuplot failed, see figures/gnuplot.log");
  for (const std::string& p : pngs_)
    if (fs::exists(dir_ / p)) pngs->push_back((dir_ / p).string());
}

}  // namespace flexid::app::report
