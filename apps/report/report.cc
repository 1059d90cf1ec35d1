#include "report/report.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "atomic_file.h"
#include "experiment_yaml.h"
#include "flexid/ancf/simulate.h"
#include "input_error.h"
#include "report/chart_assets.h"
#include "track_csv.h"
#include "calibration_yaml.h"

namespace flexid::app::report {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string fmt(double v, int digits = 4) {
  if (!std::isfinite(v)) return "&ndash;";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string base64(const std::vector<unsigned char>& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (in[i] << 16) | (in[i + 1] << 8) | in[i + 2];
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += t[v & 63];
  }
  if (i + 1 == in.size()) {
    const unsigned v = in[i] << 16;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const unsigned v = (in[i] << 16) | (in[i + 1] << 8);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

// A small CSV of numbers by column name (trace.csv); empty cells are NaN.
struct Table {
  std::map<std::string, std::vector<double>> col;
  size_t rows = 0;
  bool has(const std::string& c) const { return col.count(c) != 0; }
};

Table read_numeric_csv(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "cannot be opened");
  std::string line;
  if (!std::getline(in, line)) throw InputError(file, "is empty");
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) names.push_back(c);
  }
  Table t;
  for (const auto& n : names) t.col[n];
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    if (cells.size() != names.size())
      throw InputError(file, lineno, "has " + std::to_string(cells.size()) + " cells, the header " +
                                         std::to_string(names.size()));
    for (size_t k = 0; k < names.size(); ++k) {
      double v = kNaN;
      if (!cells[k].empty()) {
        char* end = nullptr;
        v = std::strtod(cells[k].c_str(), &end);
        if (end == cells[k].c_str()) throw InputError(file, lineno, "'" + cells[k] + "' is not a number");
      }
      t.col[names[k]].push_back(v);
    }
    ++t.rows;
  }
  return t;
}

json read_json_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "cannot be opened");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(file, std::string("is not valid JSON: ") + e.what());
  }
}

double num(const json& j, const std::string& key) {
  if (j.is_object() && j.contains(key) && j[key].is_number()) return j[key].get<double>();
  return kNaN;
}

// A numbered series decimated to at most n points (for the page; PNGs get everything).
std::vector<size_t> decimate(size_t size, size_t n) {
  std::vector<size_t> idx;
  const size_t step = std::max<size_t>(1, (size + n - 1) / n);
  for (size_t i = 0; i < size; i += step) idx.push_back(i);
  return idx;
}

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// A measured signal: the valid frames' time and value.
struct Signal {
  std::vector<double> t, v;
};

// Amplitude spectrum (Hann window, mean removed) on a grid up to fs/2, by direct summation.
void spectrum(const Signal& s, double fs, std::vector<double>* f, std::vector<double>* a) {
  const size_t n = s.v.size();
  if (n < 8 || !(fs > 0)) return;
  double mean = 0;
  for (double x : s.v) mean += x;
  mean /= n;
  const double t0 = s.t.front();
  std::vector<double> w(n);
  double wsum = 0;
  for (size_t i = 0; i < n; ++i) {
    w[i] = 0.5 - 0.5 * std::cos(2 * M_PI * (static_cast<double>(i) + 0.5) / n);
    wsum += w[i];
  }
  const double fmax = 0.5 * fs;
  const double df = std::max(fs / (4.0 * n), fmax / 3000.0);
  for (double fr = df; fr <= fmax; fr += df) {
    std::complex<double> acc(0, 0);
    for (size_t i = 0; i < n; ++i) acc += w[i] * (s.v[i] - mean) * std::polar(1.0, -2 * M_PI * fr * (s.t[i] - t0));
    f->push_back(fr);
    a->push_back(2.0 * std::abs(acc) / wsum);
  }
}

struct Peak {
  double t, a;
};

// Local maxima of |the detrended signal| on the upper side, at least 0.6 of a period apart.
std::vector<Peak> find_peaks(const Signal& s, double f1) {
  std::vector<Peak> p;
  if (s.v.size() < 5 || !(f1 > 0)) return p;
  double mean = 0;
  for (double x : s.v) mean += x;
  mean /= s.v.size();
  const double gap = 0.6 / f1;
  for (size_t i = 1; i + 1 < s.v.size(); ++i) {
    const double y = s.v[i] - mean;
    if (y > 0 && y >= s.v[i - 1] - mean && y > s.v[i + 1] - mean) {
      if (!p.empty() && s.t[i] - p.back().t < gap) {
        if (y > p.back().a) p.back() = {s.t[i], y};
      } else {
        p.push_back({s.t[i], y});
      }
    }
  }
  return p;
}

struct Figure {
  std::string id, title, caption, png;
  json spec;
};

json base_spec(int width, int height) {
  return {{"$schema", "https://vega.github.io/schema/vega-lite/v6.json"},
          {"width", width},
          {"height", height},
          {"config", {{"font", "sans-serif"}, {"axis", {{"labelFontSize", 11}, {"titleFontSize", 12}}}}}};
}

json zoom_param() { return json::array({{{"name", "zoom"}, {"select", "interval"}, {"bind", "scales"}}}); }

std::string quote(const std::string& p) {
  std::string q = "'";
  for (char c : p) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void write_dat(const fs::path& file, const std::vector<std::vector<double>>& cols) {
  std::ofstream o(file);
  const size_t n = cols.empty() ? 0 : cols[0].size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t c = 0; c < cols.size(); ++c) {
      const double v = cols[c][i];
      if (c) o << ' ';
      if (std::isfinite(v))
        o << v;
      else
        o << "NaN";
    }
    o << '\n';
  }
}

}  // namespace

ReportOutput write_report(const ReportInput& in) {
  ReportOutput out;
  const fs::path dir(in.out_dir);
  const fs::path figdir = dir / "figures";
  std::error_code ec;
  fs::create_directories(figdir, ec);
  if (ec) throw InputError(in.out_dir, "cannot create the report folder: " + ec.message());
  out.html = (dir / "report.html").string();

  std::vector<StageStatus> stages = in.stages;
  auto stage_note = [&](const std::string& name, const std::string& state, const std::string& msg) {
    for (auto& s : stages)
      if (s.name == name) {
        if (s.state == "ok" && state != "ok") {
          s.state = state;
          s.message = msg;
        }
        return;
      }
    stages.push_back({name, state, msg, 0.0});
  };

  // ---- Read what the stages left.
  std::optional<TrackTable> track;
  if (!in.track_csv.empty()) {
    try {
      track = read_track_csv(in.track_csv);
      stage_note("track", "ok", "");
    } catch (const std::exception& e) {
      stage_note("track", "failed", e.what());
    }
  }
  json id, fit;
  if (!in.identify_json.empty()) {
    try {
      id = read_json_file(in.identify_json);
      stage_note("identify", "ok", "");
    } catch (const std::exception& e) {
      stage_note("identify", "failed", e.what());
    }
  }
  if (!in.fit_json.empty()) {
    try {
      fit = read_json_file(in.fit_json);
      stage_note("fit", "ok", "");
    } catch (const std::exception& e) {
      stage_note("fit", "failed", e.what());
    }
  }
  std::optional<Table> trace;
  if (!in.trace_csv.empty()) {
    try {
      trace = read_numeric_csv(in.trace_csv);
      for (const char* c : {"t_s", "x_m", "y_m", "x_fit_m", "y_fit_m"})
        if (!trace->has(c)) throw InputError(in.trace_csv, std::string("has no column ") + c);
    } catch (const std::exception& e) {
      out.notes.push_back(std::string("trace: ") + e.what());
      trace.reset();
    }
  }

  // ---- The measured track.
  Signal mx, my;
  std::string signal_name = id.is_object() && id.contains("signal") && id["signal"].is_string()
                                ? id["signal"].get<std::string>()
                                : "y_m";
  Signal sig;
  long frames = 0, found = 0;
  double quality_sum = 0.0;
  double fps = kNaN;
  if (track) {
    frames = static_cast<long>(track->rows());
    const bool world = track->has("x_m") && track->has("y_m");
    const auto& t = track->column("t_s");
    const auto& q = track->has("quality") ? track->column("quality") : t;
    for (size_t i = 0; i < track->rows(); ++i) {
      const double qi = track->has("quality") ? q[i] : 1.0;
      if (world && qi > 0 && std::isfinite(track->column("x_m")[i]) && std::isfinite(track->column("y_m")[i])) {
        mx.t.push_back(t[i]);
        mx.v.push_back(track->column("x_m")[i]);
        my.t.push_back(t[i]);
        my.v.push_back(track->column("y_m")[i]);
      }
      if (qi > 0 && track->has("u_px") && std::isfinite(track->column("u_px")[i])) {
        ++found;
        quality_sum += qi;
      }
    }
    if (track->rows() > 1) fps = (track->rows() - 1) / (t.back() - t.front());
    if (track->has(signal_name)) {
      try {
        const Samples s = valid_samples(*track, signal_name);
        sig.t = s.t_s;
        sig.v = s.value;
      } catch (const std::exception&) {
      }
    }
  }

  // ---- Modes.
  struct Mode {
    double f = kNaN, f_std = kNaN, zeta = kNaN, zeta_std = kNaN, sigma = kNaN, delta = kNaN;
    std::vector<Peak> peaks;
  };
  std::vector<Mode> modes;
  if (id.is_object() && id.contains("modes") && id["modes"].is_array()) {
    for (const json& m : id["modes"]) {
      Mode md;
      md.f = num(m, "f_hz");
      md.f_std = num(m, "f_std_hz");
      md.zeta = num(m, "zeta");
      md.zeta_std = num(m, "zeta_std");
      md.delta = num(m, "log_decrement");
      md.sigma = num(m, "decay_rate_per_s");
      if (!std::isfinite(md.sigma) && std::isfinite(md.zeta)) md.sigma = md.zeta * 2 * M_PI * md.f;
      if (m.contains("peaks") && m["peaks"].is_array())
        for (const json& p : m["peaks"]) {
          if (p.is_object() && std::isfinite(num(p, "t_s")) && std::isfinite(num(p, "amplitude")))
            md.peaks.push_back({num(p, "t_s"), num(p, "amplitude")});
          else if (p.is_array() && p.size() >= 2 && p[0].is_number() && p[1].is_number())
            md.peaks.push_back({p[0].get<double>(), p[1].get<double>()});
        }
      modes.push_back(md);
    }
  }
  const double f1 = modes.empty() ? kNaN : modes[0].f;

  std::vector<Figure> figs;
  std::ostringstream gp;  // the gnuplot script for the PNG copies
  gp << "set terminal pngcairo size 1000,640 font 'DejaVu Sans,11' linewidth 1.2\nset grid\nset key top right\n"
        "set datafile missing 'NaN'\n";
  std::vector<std::string> gp_pngs;

  // ---- Fig. 8: measured and fitted tip path over time, residual below.
  {
    Figure fg{"fig-path-time", "Measured and fitted tip path (paper Fig. 8)",
              "The tracked marker (solid) and the fitted ANCF simulation (dashed), x and y over time; the residual "
              "measured - fitted below.",
              "fig8_path_time.png", {}};
    json rows = json::array(), res = json::array();
    bool have = false;
    if (trace) {
      const auto& t = trace->col["t_s"];
      for (size_t i : decimate(trace->rows, 2500)) {
        const double x = trace->col["x_m"][i], y = trace->col["y_m"][i];
        const double xf = trace->col["x_fit_m"][i], yf = trace->col["y_fit_m"][i];
        rows.push_back({{"t", t[i]}, {"mm", finite_or_null(1e3 * x)}, {"series", "x measured"}});
        rows.push_back({{"t", t[i]}, {"mm", finite_or_null(1e3 * xf)}, {"series", "x fitted"}});
        rows.push_back({{"t", t[i]}, {"mm", finite_or_null(1e3 * y)}, {"series", "y measured"}});
        rows.push_back({{"t", t[i]}, {"mm", finite_or_null(1e3 * yf)}, {"series", "y fitted"}});
        res.push_back({{"t", t[i]}, {"mm", finite_or_null(1e3 * (x - xf))}, {"series", "x"}});
        res.push_back({{"t", t[i]}, {"mm", finite_or_null(1e3 * (y - yf))}, {"series", "y"}});
      }
      std::vector<double> xm, ym, xf, yf, rx, ry;
      for (size_t i = 0; i < trace->rows; ++i) {
        xm.push_back(1e3 * trace->col["x_m"][i]);
        ym.push_back(1e3 * trace->col["y_m"][i]);
        xf.push_back(1e3 * trace->col["x_fit_m"][i]);
        yf.push_back(1e3 * trace->col["y_fit_m"][i]);
        rx.push_back(xm.back() - xf.back());
        ry.push_back(ym.back() - yf.back());
      }
      write_dat(figdir / "fig8_path_time.dat", {trace->col["t_s"], xm, xf, ym, yf, rx, ry});
      have = true;
    } else if (!my.t.empty()) {
      fg.caption = "The tracked marker, x and y over time (no fit trace: the fit did not run or failed).";
      for (size_t i : decimate(my.t.size(), 2500)) {
        rows.push_back({{"t", mx.t[i]}, {"mm", 1e3 * mx.v[i]}, {"series", "x measured"}});
        rows.push_back({{"t", my.t[i]}, {"mm", 1e3 * my.v[i]}, {"series", "y measured"}});
      }
      std::vector<double> xm, ym, nan(my.t.size(), kNaN);
      for (size_t i = 0; i < my.t.size(); ++i) {
        xm.push_back(1e3 * mx.v[i]);
        ym.push_back(1e3 * my.v[i]);
      }
      write_dat(figdir / "fig8_path_time.dat", {my.t, xm, nan, ym, nan, nan, nan});
      have = true;
    }
    if (have) {
      json top = base_spec(860, 300);
      top.erase("$schema");
      top.erase("config");
      top["data"] = {{"values", rows}};
      top["mark"] = {{"type", "line"}, {"strokeWidth", 1.3}};
      top["params"] = zoom_param();
      top["encoding"] = {
          {"x", {{"field", "t"}, {"type", "quantitative"}, {"title", "t [s]"}}},
          {"y", {{"field", "mm"}, {"type", "quantitative"}, {"title", "position [mm]"}}},
          {"color", {{"field", "series"}, {"type", "nominal"}, {"title", nullptr},
                     {"scale", {{"domain", {"x measured", "x fitted", "y measured", "y fitted"}},
                                {"range", {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"}}}}}},
          {"strokeDash", {{"field", "series"}, {"type", "nominal"}, {"legend", nullptr},
                          {"scale", {{"domain", {"x measured", "x fitted", "y measured", "y fitted"}},
                                     {"range", {json::array(), {6, 3}, json::array(), {6, 3}}}}}}},
          {"tooltip", {{{"field", "t"}, {"format", ".4f"}}, {{"field", "mm"}, {"format", ".3f"}}, {{"field", "series"}}}}};
      json spec = base_spec(860, 300);
      spec.erase("width");
      spec.erase("height");
      json vc = json::array({top});
      if (!res.empty()) {
        json bottom = {{"width", 860}, {"height", 140}, {"data", {{"values", res}}},
                       {"mark", {{"type", "line"}, {"strokeWidth", 1}}},
                       {"encoding",
                        {{"x", {{"field", "t"}, {"type", "quantitative"}, {"title", "t [s]"}}},
                         {"y", {{"field", "mm"}, {"type", "quantitative"}, {"title", "residual [mm]"}}},
                         {"color", {{"field", "series"}, {"type", "nominal"}, {"title", "residual"},
                                    {"scale", {{"domain", {"x", "y"}}, {"range", {"#1f77b4", "#2ca02c"}}}}}}}}};
        vc.push_back(bottom);
      }
      spec["vconcat"] = vc;
      spec["resolve"] = {{"scale", {{"color", "independent"}}}};
      fg.spec = spec;
      figs.push_back(fg);
      gp << "set output 'fig8_path_time.png'\nset multiplot layout 2,1 title 'Measured and fitted tip path'\n"
            "set lmargin 10\nset key outside right top\nset size 1,0.66\nset origin 0,0.34\nset ylabel 'position [mm]'\nunset xlabel\n"
            "plot 'fig8_path_time.dat' u 1:2 w l lc rgb '#1f77b4' t 'x measured', '' u 1:3 w l dt 2 lc rgb '#ff7f0e' t 'x fitted',"
            " '' u 1:4 w l lc rgb '#2ca02c' t 'y measured', '' u 1:5 w l dt 2 lc rgb '#d62728' t 'y fitted'\n"
            "set size 1,0.34\nset origin 0,0\nset ylabel 'residual [mm]'\nset xlabel 't [s]'\nunset title\n"
            "plot 'fig8_path_time.dat' u 1:6 w l lc rgb '#1f77b4' t 'x', '' u 1:7 w l lc rgb '#2ca02c' t 'y'\n"
            "unset multiplot\nset size 1,1\nset origin 0,0\nset key inside top right\n";
      gp_pngs.push_back("fig8_path_time.png");
    } else {
      out.notes.push_back("Fig. 8 (tip path over time): no calibrated track and no fit trace");
    }
  }

  // ---- Fig. 3 / 13: spectrum with the identified modes.
  {
    std::vector<double> f, a;
    if (!sig.t.empty() && sig.t.size() > 1) spectrum(sig, (sig.t.size() - 1) / (sig.t.back() - sig.t.front()), &f, &a);
    if (!f.empty()) {
      Figure fg{"fig-spectrum", "Spectrum and identified modes (paper Figs. 3, 13)",
                "Amplitude spectrum of " + signal_name +
                    " (Hann window, mean removed); the vertical lines are the modes identify found.",
                "fig3_spectrum.png", {}};
      json rows = json::array(), marks = json::array();
      for (size_t i : decimate(f.size(), 3000)) rows.push_back({{"f", f[i]}, {"amp_mm", std::max(1e3 * a[i], 1e-9)}});
      double fmax_show = f.back();
      if (std::isfinite(f1)) {
        double top = 0;
        for (const Mode& m : modes)
          if (std::isfinite(m.f)) top = std::max(top, m.f);
        fmax_show = std::min(f.back(), std::max(5.0 * f1, 2.0 * top));
      }
      for (size_t k = 0; k < modes.size(); ++k)
        if (std::isfinite(modes[k].f))
          marks.push_back({{"f", modes[k].f}, {"label", "f" + std::to_string(k + 1) + " = " + fmt(modes[k].f, 5) + " Hz"}});
      json spec = base_spec(860, 320);
      json line = {{"data", {{"values", rows}}},
                   {"mark", {{"type", "line"}, {"strokeWidth", 1.2}, {"color", "#1f77b4"}, {"clip", true}}},
                   {"params", zoom_param()},
                   {"encoding",
                    {{"x", {{"field", "f"}, {"type", "quantitative"}, {"title", "frequency [Hz]"},
                            {"scale", {{"domain", {0, fmax_show}}}}}},
                     {"y", {{"field", "amp_mm"}, {"type", "quantitative"}, {"title", "amplitude [mm]"},
                            {"scale", {{"type", "log"}}}}},
                     {"tooltip", {{{"field", "f"}, {"format", ".4f"}}, {{"field", "amp_mm"}, {"format", ".4g"}}}}}}};
      json layers = json::array({line});
      if (!marks.empty()) {
        layers.push_back({{"data", {{"values", marks}}},
                          {"mark", {{"type", "rule"}, {"color", "#d62728"}, {"strokeDash", {4, 3}}}},
                          {"encoding", {{"x", {{"field", "f"}, {"type", "quantitative"}}}, {"tooltip", {{"field", "label"}}}}}});
        layers.push_back({{"data", {{"values", marks}}},
                          {"mark", {{"type", "text"}, {"color", "#d62728"}, {"align", "left"}, {"dx", 4}, {"dy", -6},
                                    {"y", 12}}},
                          {"encoding", {{"x", {{"field", "f"}, {"type", "quantitative"}}}, {"text", {{"field", "label"}}}}}});
      }
      spec["layer"] = layers;
      fg.spec = spec;
      figs.push_back(fg);
      std::vector<double> amm;
      for (double v : a) amm.push_back(std::max(1e3 * v, 1e-9));
      write_dat(figdir / "fig3_spectrum.dat", {f, amm});
      gp << "set output 'fig3_spectrum.png'\nset title 'Spectrum of " << signal_name
         << " and identified modes'\nset logscale y\nset xlabel 'frequency [Hz]'\nset ylabel 'amplitude [mm]'\n"
         << "set xrange [0:" << fmax_show << "]\n";
      for (size_t k = 0; k < modes.size(); ++k)
        if (std::isfinite(modes[k].f))
          gp << "set arrow from " << modes[k].f << ", graph 0 to " << modes[k].f
             << ", graph 1 nohead dt 2 lc rgb '#d62728'\nset label 'f" << k + 1 << " = " << fmt(modes[k].f, 5)
             << " Hz' at " << modes[k].f << ", graph 0.95 offset 0.5,0 tc rgb '#d62728'\n";
      gp << "plot 'fig3_spectrum.dat' u 1:2 w l lc rgb '#1f77b4' t '" << signal_name
         << "'\nunset logscale y\nunset arrow\nunset label\nset autoscale x\nunset title\n";
      gp_pngs.push_back("fig3_spectrum.png");
    } else {
      out.notes.push_back("Fig. 3 (spectrum): no track signal " + signal_name);
    }
  }

  // ---- Fig. 12: decay envelope with the decrement fit.
  if (!sig.t.empty() && std::isfinite(f1)) {
    std::vector<Peak> peaks = modes[0].peaks;
    const bool own = peaks.empty();
    if (own) peaks = find_peaks(sig, f1);
    double mean = 0;
    for (double v : sig.v) mean += v;
    mean /= sig.v.size();
    double sigma = modes[0].sigma;
    if (!std::isfinite(sigma) && std::isfinite(modes[0].delta)) sigma = modes[0].delta * f1;
    if (!peaks.empty()) {
      Figure fg{"fig-decay", "Decay envelope and logarithmic decrement (paper Fig. 12)",
                "The detrended " + signal_name + ", its peaks" + std::string(own ? " (found here)" : " (from identify)") +
                    " and the envelope A1 exp(-zeta1 omega1 (t - t1)) with identify's first-mode damping.",
                "fig12_decay.png", {}};
      json srows = json::array(), prow = json::array(), erow = json::array();
      for (size_t i : decimate(sig.t.size(), 3000)) srows.push_back({{"t", sig.t[i]}, {"mm", 1e3 * (sig.v[i] - mean)}});
      for (const Peak& p : peaks) prow.push_back({{"t", p.t}, {"mm", 1e3 * p.a}});
      std::vector<double> et, ea;
      if (std::isfinite(sigma)) {
        const double t1 = peaks.front().t, a1 = peaks.front().a;
        for (int k = 0; k <= 200; ++k) {
          const double t = sig.t.front() + (sig.t.back() - sig.t.front()) * k / 200.0;
          const double e = 1e3 * a1 * std::exp(-sigma * (t - t1));
          erow.push_back({{"t", t}, {"mm", e}, {"side", "+"}});
          erow.push_back({{"t", t}, {"mm", -e}, {"side", "-"}});
          et.push_back(t);
          ea.push_back(e);
        }
      }
      json spec = base_spec(860, 300);
      json layers = json::array();
      layers.push_back({{"data", {{"values", srows}}},
                        {"mark", {{"type", "line"}, {"strokeWidth", 0.8}, {"color", "#9ab"}}},
                        {"params", zoom_param()},
                        {"encoding",
                         {{"x", {{"field", "t"}, {"type", "quantitative"}, {"title", "t [s]"}}},
                          {"y", {{"field", "mm"}, {"type", "quantitative"}, {"title", signal_name + " - mean [mm]"}}}}}});
      layers.push_back({{"data", {{"values", prow}}},
                        {"mark", {{"type", "point"}, {"filled", true}, {"color", "#1f77b4"}, {"size", 30}}},
                        {"encoding",
                         {{"x", {{"field", "t"}, {"type", "quantitative"}}},
                          {"y", {{"field", "mm"}, {"type", "quantitative"}}},
                          {"tooltip", {{{"field", "t"}, {"format", ".4f"}}, {{"field", "mm"}, {"format", ".4f"}}}}}}});
      if (!erow.empty())
        layers.push_back({{"data", {{"values", erow}}},
                          {"mark", {{"type", "line"}, {"color", "#d62728"}, {"strokeDash", {6, 3}}}},
                          {"encoding",
                           {{"x", {{"field", "t"}, {"type", "quantitative"}}},
                            {"y", {{"field", "mm"}, {"type", "quantitative"}}},
                            {"detail", {{"field", "side"}, {"type", "nominal"}}}}}});
      spec["layer"] = layers;
      fg.spec = spec;
      figs.push_back(fg);
      std::vector<double> sm, pt, pa;
      for (double v : sig.v) sm.push_back(1e3 * (v - mean));
      for (const Peak& p : peaks) {
        pt.push_back(p.t);
        pa.push_back(1e3 * p.a);
      }
      write_dat(figdir / "fig12_signal.dat", {sig.t, sm});
      write_dat(figdir / "fig12_peaks.dat", {pt, pa});
      write_dat(figdir / "fig12_envelope.dat", {et, ea});
      gp << "set output 'fig12_decay.png'\nset title 'Decay envelope (logarithmic decrement)'\nset xlabel 't [s]'\n"
            "set ylabel '"
         << signal_name
         << " - mean [mm]'\nplot 'fig12_signal.dat' u 1:2 w l lc rgb '#99aabb' t 'signal', 'fig12_peaks.dat' u 1:2 w p "
            "pt 7 ps 0.6 lc rgb '#1f77b4' t 'peaks'"
         << (et.empty() ? "" : ", 'fig12_envelope.dat' u 1:2 w l dt 2 lc rgb '#d62728' t 'envelope', '' u 1:(-$2) w l dt 2 lc rgb '#d62728' notitle")
         << "\nunset title\n";
      gp_pngs.push_back("fig12_decay.png");
    }
  } else {
    out.notes.push_back("Fig. 12 (decay): needs a track and identify's first mode");
  }

  // ---- Fig. 10: the tip's path in the plane.
  if (!my.t.empty() || trace) {
    Figure fg{"fig-path-plane", "Tip path in the plane (paper Fig. 10)",
              "The marker's path in the world frame (x along the undeformed beam, y up), measured and fitted.",
              "fig10_path_plane.png", {}};
    json rows = json::array();
    std::vector<double> xs, ys, xf, yf;
    if (trace) {
      for (size_t i = 0; i < trace->rows; ++i) {
        xs.push_back(1e3 * trace->col["x_m"][i]);
        ys.push_back(1e3 * trace->col["y_m"][i]);
        xf.push_back(1e3 * trace->col["x_fit_m"][i]);
        yf.push_back(1e3 * trace->col["y_fit_m"][i]);
      }
    } else {
      for (size_t i = 0; i < my.t.size(); ++i) {
        xs.push_back(1e3 * mx.v[i]);
        ys.push_back(1e3 * my.v[i]);
        xf.push_back(kNaN);
        yf.push_back(kNaN);
      }
    }
    for (size_t i : decimate(xs.size(), 2500)) {
      rows.push_back({{"i", i}, {"x", finite_or_null(xs[i])}, {"y", finite_or_null(ys[i])}, {"series", "measured"}});
      if (std::isfinite(xf[i]))
        rows.push_back({{"i", i}, {"x", xf[i]}, {"y", yf[i]}, {"series", "fitted"}});
    }
    json spec = base_spec(560, 480);
    spec["data"] = {{"values", rows}};
    spec["mark"] = {{"type", "line"}, {"strokeWidth", 1}};
    spec["params"] = zoom_param();
    spec["encoding"] = {
        {"x", {{"field", "x"}, {"type", "quantitative"}, {"title", "x [mm]"}, {"scale", {{"zero", false}}}}},
        {"y", {{"field", "y"}, {"type", "quantitative"}, {"title", "y [mm]"}, {"scale", {{"zero", false}}}}},
        {"order", {{"field", "i"}, {"type", "quantitative"}}},
        {"color", {{"field", "series"}, {"type", "nominal"}, {"title", nullptr},
                   {"scale", {{"domain", {"measured", "fitted"}}, {"range", {"#1f77b4", "#ff7f0e"}}}}}},
        {"strokeDash", {{"field", "series"}, {"type", "nominal"}, {"legend", nullptr},
                        {"scale", {{"domain", {"measured", "fitted"}}, {"range", {json::array(), {6, 3}}}}}}}};
    fg.spec = spec;
    figs.push_back(fg);
    write_dat(figdir / "fig10_path_plane.dat", {xs, ys, xf, yf});
    gp << "set output 'fig10_path_plane.png'\nset terminal pngcairo size 800,700 font 'DejaVu Sans,11'\n"
          "set title 'Tip path in the plane'\nset xlabel 'x [mm]'\nset ylabel 'y [mm]'\nset size ratio -1\n"
          "plot 'fig10_path_plane.dat' u 1:2 w l lc rgb '#1f77b4' t 'measured', '' u 3:4 w l dt 2 lc rgb '#ff7f0e' t 'fitted'\n"
          "set size noratio\nunset title\nset terminal pngcairo size 1000,640 font 'DejaVu Sans,11'\n";
    gp_pngs.push_back("fig10_path_plane.png");
  } else {
    out.notes.push_back("Fig. 10 (tip path in the plane): no calibrated track");
  }

  // ---- Fig. 6: simulated beam shapes at chosen instants over the first frame of the footage.
  {
    std::string why;
    try {
      if (in.experiment.empty() || in.calibration.empty()) throw std::runtime_error("needs the experiment and calibration");
      const ExperimentFile file = read_experiment_file(in.experiment);
      if (file.is_plate()) throw std::runtime_error("the plate's shapes are drawn by the plate figures");
      ancf::BeamExperiment ex = std::get<ancf::BeamExperiment>(file.experiment);
      const tracker::CameraCalibration cal = read_calibration(in.calibration);
      ancf::CantileverModel model(ex.structure);
      ancf::Parameters<double> p = model.nominal_parameters();
      std::string which = "the experiment's parameters";
      if (std::isfinite(num(fit, "youngs_modulus_pa"))) {
        p.stiffness_factor = num(fit, "youngs_modulus_pa") / ex.structure.youngs_modulus_pa;
        which = "the fitted E";
        if (std::isfinite(num(fit, "alpha_per_s"))) {
          p.alpha_per_s = num(fit, "alpha_per_s");
          which += " and alpha";
        }
      }
      const double period = std::isfinite(f1) && f1 > 0 ? 1.0 / f1 : 1.0;
      ex.simulation.duration_s = std::min(ex.simulation.duration_s, period * 1.0001);
      std::vector<Eigen::VectorXd> shapes;
      const ancf::MarkerPath<double, 2> path = ancf::simulate_marker(model, ex, p, nullptr, &shapes);
      cv::Mat frame;
      if (!in.video.empty()) {
        if (fs::is_directory(in.video)) {
          std::vector<fs::path> imgs;
          for (const auto& e : fs::directory_iterator(in.video)) {
            const std::string x = e.path().extension().string();
            if (x == ".png" || x == ".tif" || x == ".tiff") imgs.push_back(e.path());
          }
          std::sort(imgs.begin(), imgs.end());
          if (!imgs.empty()) frame = cv::imread(imgs.front().string(), cv::IMREAD_UNCHANGED);
        } else {
          cv::VideoCapture cap(in.video, cv::CAP_FFMPEG);
          if (cap.isOpened()) cap.read(frame);
        }
        if (!frame.empty()) {
          if (frame.depth() == CV_16U) frame.convertTo(frame, CV_8U, 255.0 / 65535.0);
          if (frame.channels() == 1) cv::cvtColor(frame, frame, cv::COLOR_GRAY2BGR);
        }
      }
      const int n_shapes = 9;
      std::vector<std::vector<cv::Point2d>> polys;
      std::vector<double> times;
      for (int k = 0; k < n_shapes; ++k) {
        const double t = period * k / (n_shapes - 1);
        size_t best = 0;
        for (size_t i = 0; i < path.t_s.size(); ++i)
          if (std::abs(path.t_s[i] - t) < std::abs(path.t_s[best] - t)) best = i;
        std::vector<cv::Point2d> poly;
        for (const Eigen::Vector2d& w : model.centreline(shapes[best], 8))
          poly.push_back(cal.world_to_image({w.x(), w.y()}));
        polys.push_back(poly);
        times.push_back(path.t_s[best]);
      }
      int W = frame.empty() ? 0 : frame.cols, H = frame.empty() ? 0 : frame.rows;
      if (frame.empty()) {
        double umax = 0, vmax = 0;
        for (const auto& poly : polys)
          for (const auto& q : poly) {
            umax = std::max(umax, q.x);
            vmax = std::max(vmax, q.y);
          }
        W = static_cast<int>(umax + 40);
        H = static_cast<int>(vmax + 40);
        frame = cv::Mat(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
        out.notes.push_back("Fig. 6: the footage's first frame could not be read; shapes drawn on white");
      }
      // Measured marker positions at the same instants, when the track has pixels.
      json rows = json::array(), pts = json::array();
      for (size_t k = 0; k < polys.size(); ++k) {
        char label[32];
        std::snprintf(label, sizeof label, "t = %.3f s", times[k]);
        for (size_t i = 0; i < polys[k].size(); ++i)
          rows.push_back({{"u", polys[k][i].x}, {"v", polys[k][i].y}, {"i", i}, {"instant", label}});
        if (track && track->has("u_px") && track->has("v_px")) {
          const auto& tt = track->column("t_s");
          size_t best = 0;
          for (size_t i = 0; i < tt.size(); ++i)
            if (std::abs(tt[i] - times[k]) < std::abs(tt[best] - times[k])) best = i;
          const double u = track->column("u_px")[best], v = track->column("v_px")[best];
          if (std::isfinite(u) && std::isfinite(v)) pts.push_back({{"u", u}, {"v", v}, {"instant", label}});
        }
      }
      // PNG copy: the polylines drawn onto the frame.
      cv::Mat over = frame.clone();
      for (size_t k = 0; k < polys.size(); ++k) {
        const double h = 240.0 * k / polys.size();  // OpenCV hue 0..180
        cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(h / 2, 220, 230)), bgr;
        cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
        const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
        std::vector<cv::Point> ip;
        for (const auto& q : polys[k]) ip.emplace_back(cvRound(q.x * 16), cvRound(q.y * 16));
        cv::polylines(over, ip, false, cv::Scalar(c[0], c[1], c[2]), 2, cv::LINE_AA, 4);
      }
      for (const json& q : pts)
        cv::circle(over, {cvRound(q["u"].get<double>() * 16), cvRound(q["v"].get<double>() * 16)}, 4 * 16,
                   cv::Scalar(0, 0, 255), 1, cv::LINE_AA, 4);
      cv::putText(over, "simulated shapes, " + which, {8, H - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                  cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      const std::string png6 = (figdir / "fig6_shapes.png").string();
      if (cv::imwrite(png6, over)) out.pngs.push_back(png6);
      std::vector<unsigned char> buf;
      cv::imencode(".png", frame, buf);
      Figure fg{"fig-shapes", "Beam shapes over the first frame (paper Fig. 6)",
                "Simulated centrelines (" + which + ") at " + std::to_string(n_shapes) +
                    " instants over one period, drawn over the footage's first frame; circles: the tracked marker at "
                    "those instants.",
                "fig6_shapes.png", {}};
      json spec = base_spec(W, H);
      spec["autosize"] = {{"type", "none"}, {"contains", "padding"}};
      spec["padding"] = {{"left", 45}, {"top", 10}, {"right", 110}, {"bottom", 40}};
      const json xs = {{"domain", {-0.5, W - 0.5}}, {"nice", false}, {"zero", false}};
      const json ys = {{"domain", {H - 0.5, -0.5}}, {"nice", false}, {"zero", false}};
      json layers = json::array();
      layers.push_back({{"data", {{"values", json::array({{{"u", -0.5}, {"v", -0.5}}})}}},
                        {"mark", {{"type", "image"}, {"width", W}, {"height", H}, {"align", "left"}, {"baseline", "top"},
                                  {"aspect", false}}},
                        {"encoding",
                         {{"x", {{"field", "u"}, {"type", "quantitative"}, {"scale", xs}, {"title", "u [px]"}}},
                          {"y", {{"field", "v"}, {"type", "quantitative"}, {"scale", ys}, {"title", "v [px]"}}},
                          {"url", {{"value", "data:image/png;base64," + base64(buf)}}}}}});
      layers.push_back({{"data", {{"values", rows}}},
                        {"mark", {{"type", "line"}, {"strokeWidth", 2}}},
                        {"params", zoom_param()},
                        {"encoding",
                         {{"x", {{"field", "u"}, {"type", "quantitative"}, {"scale", xs}}},
                          {"y", {{"field", "v"}, {"type", "quantitative"}, {"scale", ys}}},
                          {"order", {{"field", "i"}, {"type", "quantitative"}}},
                          {"color", {{"field", "instant"}, {"type", "nominal"}, {"scale", {{"scheme", "turbo"}}}}},
                          {"tooltip", {{"field", "instant"}}}}}});
      if (!pts.empty())
        layers.push_back({{"data", {{"values", pts}}},
                          {"mark", {{"type", "point"}, {"shape", "circle"}, {"size", 80}, {"color", "#ff2020"}}},
                          {"encoding",
                           {{"x", {{"field", "u"}, {"type", "quantitative"}, {"scale", xs}}},
                            {"y", {{"field", "v"}, {"type", "quantitative"}, {"scale", ys}}},
                            {"tooltip", {{"field", "instant"}}}}}});
      spec["layer"] = layers;
      fg.spec = spec;
      figs.push_back(fg);
    } catch (const std::exception& e) {
      out.notes.push_back(std::string("Fig. 6 (beam shapes): ") + e.what());
    }
  }
  out.figures = static_cast<int>(figs.size());

  // ---- PNG copies with gnuplot.
  {
    std::ofstream(figdir / "figures.gp") << gp.str();
    if (!gp_pngs.empty()) {
      if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
        out.notes.push_back("PNG figures: gnuplot is not installed (scripts/setup.sh installs gnuplot-nox); the data "
                            "and script are in figures/");
      } else {
        const std::string cmd = "cd " + quote(figdir.string()) + " && gnuplot figures.gp > gnuplot.log 2>&1";
        if (std::system(cmd.c_str()) != 0)
          out.notes.push_back("PNG figures: gnuplot failed, see figures/gnuplot.log");
        for (const std::string& p : gp_pngs)
          if (fs::exists(figdir / p)) out.pngs.push_back((figdir / p).string());
      }
    }
  }

  // ---- The table.
  auto mode_val = [&](size_t k, double Mode::*m) { return k < modes.size() ? modes[k].*m : kNaN; };
  const json ray = id.is_object() && id.contains("rayleigh") ? id["rayleigh"] : json::object();
  struct Row {
    std::string name, unit;
    double scale, id_v, id_s, fit_v, fit_s;
    std::string truth_key;
  };
  const std::vector<Row> table = {
      {"E (Young's modulus)", "GPa", 1e-9, num(id, "youngs_modulus_pa"), num(id, "youngs_modulus_std_pa"),
       num(fit, "youngs_modulus_pa"), num(fit, "youngs_modulus_std_pa"), "youngs_modulus_pa"},
      {"&alpha; (Rayleigh, mass)", "1/s", 1.0, num(ray, "alpha_per_s"), num(ray, "alpha_std_per_s"),
       num(fit, "alpha_per_s"), num(fit, "alpha_std_per_s"), "alpha_per_s"},
      {"&beta; (Rayleigh, stiffness)", "s", 1.0, num(ray, "beta_s"), num(ray, "beta_std_s"), num(fit, "beta_s"),
       num(fit, "beta_std_s"), "beta_s"},
      {"f<sub>1</sub>", "Hz", 1.0, mode_val(0, &Mode::f), mode_val(0, &Mode::f_std), kNaN, kNaN, "f1_hz"},
      {"f<sub>2</sub>", "Hz", 1.0, mode_val(1, &Mode::f), mode_val(1, &Mode::f_std), kNaN, kNaN, "f2_hz"},
      {"&zeta;<sub>1</sub>", "", 1.0, mode_val(0, &Mode::zeta), mode_val(0, &Mode::zeta_std), kNaN, kNaN, "zeta1"},
      {"&zeta;<sub>2</sub>", "", 1.0, mode_val(1, &Mode::zeta), mode_val(1, &Mode::zeta_std), kNaN, kNaN, "zeta2"},
      {"time shift", "ms", 1e3, kNaN, kNaN, num(fit, "time_shift_s"), num(fit, "time_shift_std_s"), ""},
      {"residual RMS", "mm", 1e3, kNaN, kNaN, num(fit, "rms_residual_m"), kNaN, ""},
  };
  const bool has_truth = !in.truth.empty();
  std::ostringstream tab;
  tab << "<table class=\"params\"><thead><tr><th>quantity</th><th>unit</th><th>identify</th><th>fit</th>"
      << (has_truth ? "<th>true</th><th>fit / true &minus; 1</th>" : "") << "</tr></thead><tbody>\n";
  auto cell = [&](double v, double s, double scale) {
    if (!std::isfinite(v)) return std::string("<td>&ndash;</td>");
    std::string c = "<td>" + fmt(v * scale, 6);
    if (std::isfinite(s)) c += " &plusmn; " + fmt(s * scale, 2);
    return c + "</td>";
  };
  for (const Row& r : table) {
    tab << "<tr><td>" << r.name << "</td><td>" << r.unit << "</td>" << cell(r.id_v, r.id_s, r.scale)
        << cell(r.fit_v, r.fit_s, r.scale);
    if (has_truth) {
      const auto it = r.truth_key.empty() ? in.truth.end() : in.truth.find(r.truth_key);
      const double tv = it == in.truth.end() ? kNaN : it->second;
      tab << cell(tv, kNaN, r.scale);
      const double best = std::isfinite(r.fit_v) ? r.fit_v : r.id_v;
      if (std::isfinite(tv) && tv != 0.0 && std::isfinite(best)) {
        char b[32];
        std::snprintf(b, sizeof b, "%+.3f %%", 100.0 * (best / tv - 1.0));
        tab << "<td>" << b << "</td>";
      } else {
        tab << "<td>&ndash;</td>";
      }
    }
    tab << "</tr>\n";
  }
  tab << "</tbody></table>\n";
  // Fit termination and tracking quality.
  std::ostringstream facts;
  facts << "<ul class=\"facts\">";
  if (fit.is_object() && !fit.empty()) {
    std::string term;
    if (fit.contains("converged") && fit["converged"].is_boolean())
      term = fit["converged"].get<bool>() ? "converged" : "did not converge";
    for (const char* k : {"termination", "message", "termination_type"})
      if (fit.contains(k) && fit[k].is_string()) term += (term.empty() ? "" : ": ") + fit[k].get<std::string>();
    if (fit.contains("iterations") && fit["iterations"].is_number())
      term += " after " + std::to_string(fit["iterations"].get<long>()) + " iterations";
    facts << "<li>Fit termination: " << html_escape(term.empty() ? "not reported" : term) << "</li>";
  }
  if (track) {
    facts << "<li>Tracking: " << frames << " frames, " << found << " found, " << frames - found << " lost ("
          << fmt(frames ? 100.0 * (frames - found) / frames : 0.0, 3) << " %), mean quality "
          << fmt(found ? quality_sum / found : kNaN, 3);
    if (std::isfinite(fps)) facts << ", " << fmt(fps, 6) << " frames/s";
    facts << "</li>";
  }
  if (has_truth && !in.truth_source.empty()) facts << "<li>True values: " << html_escape(in.truth_source) << "</li>";
  facts << "</ul>\n";

  // ---- Stages.
  std::ostringstream st;
  st << "<table class=\"stages\"><thead><tr><th>stage</th><th>state</th><th>time</th><th>message</th></tr></thead><tbody>\n";
  for (const StageStatus& s : stages)
    st << "<tr class=\"" << (s.state == "ok" ? "ok" : s.state == "failed" ? "failed" : "notrun") << "\"><td>"
       << html_escape(s.name) << "</td><td>" << html_escape(s.state) << "</td><td>"
       << (s.seconds > 0 ? fmt(s.seconds, 3) + " s" : "") << "</td><td>" << html_escape(s.message) << "</td></tr>\n";
  st << "</tbody></table>\n";

  // ---- The page.
  const ChartLibrary lib = chart_library();
  json specs = json::object();
  for (const Figure& f : figs) specs[f.id] = f.spec;
  std::string specs_text = specs.dump();
  for (size_t pos = 0; (pos = specs_text.find("</", pos)) != std::string::npos; pos += 3) specs_text.replace(pos, 2, "<\\/");
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" << html_escape(in.title)
    << "</title>\n<style>\n"
       "body{font-family:sans-serif;margin:24px auto;max-width:1000px;color:#222}\n"
       "h1{font-size:22px}h2{font-size:17px;margin-top:28px;border-bottom:1px solid #ccc}\n"
       "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;padding:3px 9px;text-align:left}\n"
       "tr.failed td{background:#fde2e2}tr.notrun td{color:#888}tr.ok td:nth-child(2){color:#176117}\n"
       ".fig{margin:12px 0 26px 0}.caption{font-size:13px;color:#444;margin:4px 0}\n"
       ".note{background:#fff6d6;padding:6px 10px;border-left:4px solid #e0b000;margin:6px 0;font-size:13px}\n"
       "#script-errors{color:#b00000;white-space:pre-wrap}\n"
       "body.only .fig{display:none}body.only .fig.shown{display:block}body.only .text{display:none}\n"
       "</style>\n</head>\n<body>\n<div class=\"text\"><h1>"
    << html_escape(in.title) << "</h1>\n";
  if (!in.video.empty()) h << "<p>Footage: <code>" << html_escape(in.video) << "</code></p>\n";
  h << "<h2>Stages</h2>\n" << st.str() << "<h2>Parameters</h2>\n" << tab.str() << facts.str();
  if (!lib.problem.empty())
    h << "<div class=\"note\">Interactive figures unavailable: " << html_escape(lib.problem)
      << ". The PNG figures in figures/ are complete.</div>\n";
  for (const std::string& n : out.notes) h << "<div class=\"note\">" << html_escape(n) << "</div>\n";
  h << "<pre id=\"script-errors\"></pre>\n<p class=\"caption\">Drag to pan, wheel to zoom, double-click to reset. "
       "PNG copies for a paper are beside this page in figures/.</p></div>\n";
  for (const Figure& f : figs)
    h << "<div class=\"fig\" id=\"box-" << f.id << "\"><h2>" << html_escape(f.title) << "</h2>\n<div id=\"" << f.id
      << "\" class=\"plot\"></div>\n<p class=\"caption\">" << html_escape(f.caption) << " PNG: <a href=\"figures/"
      << f.png << "\">figures/" << f.png << "</a></p></div>\n";
  h << "<div class=\"text\"><h2>About</h2><p class=\"caption\">Made by flexid; interactive figures by "
    << html_escape(lib.names.empty() ? "(none)" : lib.names)
    << " (BSD-3-Clause), inlined below with their licences.</p></div>\n"
    << "<!--\n" << html_escape(lib.licences) << "\n-->\n";
  h << "<script>\n" << lib.script << "\n</script>\n";
  h << "<script>\n"
       "const FLEXID_SPECS = "
    << specs_text
    << ";\n"
       "(function(){\n"
       "  const errors = [];\n"
       "  const show = () => { document.getElementById('script-errors').textContent = errors.join('\\n');\n"
       "    document.body.dataset.scriptErrors = String(errors.length); };\n"
       "  window.addEventListener('error', e => { errors.push('script error: ' + e.message); show(); });\n"
       "  const only = new URLSearchParams(location.search).get('only');\n"
       "  if (only) { document.body.classList.add('only'); const b = document.getElementById('box-' + only);\n"
       "    if (b) b.classList.add('shown'); }\n"
       "  async function main() {\n"
       "    let rendered = 0;\n"
       "    const ids = Object.keys(FLEXID_SPECS);\n"
       "    document.body.dataset.plotsExpected = String(ids.length);\n"
       "    if (typeof vega === 'undefined' || typeof vegaLite === 'undefined') {\n"
       "      errors.push('the charting library is not in this page'); show(); document.body.dataset.plotsRendered = '0';\n"
       "      return; }\n"
       "    for (const id of ids) {\n"
       "      try {\n"
       "        const compiled = vegaLite.compile(FLEXID_SPECS[id]).spec;\n"
       "        const view = new vega.View(vega.parse(compiled), {renderer: 'svg', container: '#' + id, hover: true});\n"
       "        await view.runAsync();\n"
       "        rendered++;\n"
       "      } catch (e) { errors.push(id + ': ' + e); }\n"
       "    }\n"
       "    document.body.dataset.plotsRendered = String(rendered);\n"
       "    // Where each figure is on the page (for a screenshot test): id:left,top,width,height;...\n"
       "    document.body.dataset.layout = ids.map(id => { const r = document.getElementById(id).getBoundingClientRect();\n"
       "      return id + ':' + [r.left + scrollX, r.top + scrollY, r.width, r.height].map(Math.round).join(','); }).join(';');\n"
       "    show();\n"
       "  }\n"
       "  main();\n"
       "})();\n"
       "</script>\n</body></html>\n";
  write_file_atomically(out.html, h.str());
  return out;
}

}  // namespace flexid::app::report
