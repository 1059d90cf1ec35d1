#include "report/report_data.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "input_error.h"

namespace flexid::app::report {

using json = nlohmann::json;

double json_number(const json& j, const std::string& key) {
  if (j.is_object() && j.contains(key) && j[key].is_number()) return j[key].get<double>();
  return kNaN;
}

SignalUnit signal_unit(const std::string& name) {
  auto ends = [&](const char* tail) {
    const std::string t(tail);
    return name.size() >= t.size() && name.compare(name.size() - t.size(), t.size(), t) == 0;
  };
  if (ends("_m")) return {"mm", 1e3};
  if (ends("_px")) return {"px", 1.0};
  return {"", 1.0};
}

bool TipPath::has_z() const {
  for (double v : z)
    if (std::isfinite(v)) return true;
  return false;
}

bool TipPath::has_z_fit() const {
  for (double v : z_fit)
    if (std::isfinite(v)) return true;
  return false;
}

namespace {

json read_json_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "cannot be opened");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(file, std::string("is not valid JSON: ") + e.what());
  }
}

// A stage's state from its file: a problem replaces an "ok" from the run; a stage the run did not
// list is added.
void stage_note(std::vector<StageStatus>* stages, const std::string& name, const std::string& state,
                const std::string& msg) {
  for (auto& s : *stages)
    if (s.name == name) {
      if (s.state == "ok" && state != "ok") {
        s.state = state;
        s.message = msg;
      }
      return;
    }
  stages->push_back({name, state, msg, 0.0});
}

// Reads one stage's file with `read`; its error is the stage's failure.
template <class Read>
void read_stage(ReportData* d, const std::string& stage, const std::string& file, Read read) {
  if (file.empty()) return;
  try {
    read(file);
    stage_note(&d->stages, stage, "ok", "");
  } catch (const std::exception& e) {
    stage_note(&d->stages, stage, "failed", e.what());
  }
}

bool has_finite(const TrackTable& t, const std::string& column) {
  if (!t.has(column)) return false;
  for (double v : t.column(column))
    if (std::isfinite(v)) return true;
  return false;
}

std::string fmt_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

void read_trace(ReportData* d, const std::string& file) {
  if (file.empty()) return;
  try {
    NumericTable t = read_numeric_csv(file);
    if (t.rows == 0) throw InputError(file, "has no rows");
    for (const char* c : {"t_s", "x_m", "y_m", "x_fit_m", "y_fit_m"})
      if (!t.has(c)) throw InputError(file, std::string("has no column ") + c);
    const std::vector<double> nan(t.rows, kNaN);
    auto column = [&](const char* c) { return t.has(c) ? t.col[c] : nan; };
    TipPath& p = d->path;
    p = {column("t_s"), column("x_m"), column("y_m"), column("z_m"), column("x_fit_m"), column("y_fit_m"),
         column("z_fit_m"), true};
    if (t.has("u_px") && t.has("v_px") && t.has("u_fit_px") && t.has("v_fit_px"))
      d->pixels = {column("t_s"), column("u_px"), column("v_px"), column("u_fit_px"), column("v_fit_px")};
    if (t.has("z_fit_m")) d->plate = true;
  } catch (const std::exception& e) {
    d->notes.push_back(std::string("trace: ") + e.what());
  }
}

// The track's statistics, identify's signal in it and, without a trace, the measured path.
void read_track_signals(ReportData* d) {
  if (!d->track) return;
  const TrackTable& tr = *d->track;
  TrackStats& st = d->stats;
  st.frames = static_cast<long>(tr.rows());
  const bool world = tr.has("x_m") && tr.has("y_m");
  const auto& t = tr.column("t_s");
  const bool has_q = tr.has("quality");
  const std::vector<double>* z = tr.has("z_m") ? &tr.column("z_m") : nullptr;
  const bool own_path = !d->path.fitted;
  for (size_t i = 0; i < tr.rows(); ++i) {
    const double qi = has_q ? tr.column("quality")[i] : 1.0;
    if (own_path && world && qi > 0 && std::isfinite(tr.column("x_m")[i]) && std::isfinite(tr.column("y_m")[i])) {
      TipPath& p = d->path;
      p.t.push_back(t[i]);
      p.x.push_back(tr.column("x_m")[i]);
      p.y.push_back(tr.column("y_m")[i]);
      p.z.push_back(z ? (*z)[i] : kNaN);
      p.x_fit.push_back(kNaN);
      p.y_fit.push_back(kNaN);
      p.z_fit.push_back(kNaN);
    }
    if (qi > 0 && tr.has("u_px") && std::isfinite(tr.column("u_px")[i])) {
      ++st.found;
      st.quality_sum += qi;
    }
  }
  if (tr.rows() > 1) st.fps = (tr.rows() - 1) / (t.back() - t.front());
  if (d->path.size() == 0 && d->pixels.size() == 0 && tr.has("u_px") && tr.has("v_px")) {
    // An uncalibrated track: the marker in pixels, measured only.
    const std::vector<double> nan(tr.rows(), kNaN);
    std::vector<double> u = tr.column("u_px"), v = tr.column("v_px");
    for (size_t i = 0; i < tr.rows(); ++i)
      if (has_q && !(tr.column("quality")[i] > 0)) u[i] = v[i] = kNaN;
    d->pixels = {t, u, v, nan, nan};
  }
  if (tr.has(d->signal_name)) {
    try {
      d->signal = valid_samples(tr, d->signal_name);
    } catch (const std::exception&) {
    }
  }
}

// Damping against amplitude: the sliding windows when identify.json has them, else the bands.
void read_amplitude_damping(const json& m, Mode* md) {
  if (!(m.contains("peak_decrement") && m["peak_decrement"].is_object())) return;
  const json& pd = m["peak_decrement"];
  if (pd.contains("sliding_windows") && pd["sliding_windows"].is_object()) {
    const json& w = pd["sliding_windows"];
    auto at = [&](const char* key, size_t i) {
      return w.contains(key) && w[key].is_array() && i < w[key].size() && w[key][i].is_number() ? w[key][i].get<double>()
                                                                                                : kNaN;
    };
    const size_t n = w.contains("amplitude") && w["amplitude"].is_array() ? w["amplitude"].size() : 0;
    for (size_t i = 0; i < n; ++i) {
      AmplitudeDamping a;
      a.t_s = at("t_s", i);
      a.amplitude = at("amplitude", i);
      a.zeta = at("zeta", i);
      a.zeta_std = at("zeta_std", i);
      if (std::isfinite(a.amplitude) && std::isfinite(a.zeta)) md->damping.push_back(a);
    }
    const double cycles = json_number(w, "cycles_per_window");
    md->damping_source = "sliding windows" + (std::isfinite(cycles) ? " of " + fmt_number(cycles) + " cycles" : "");
    if (!md->damping.empty()) return;
  }
  if (!(pd.contains("amplitude_bands") && pd["amplitude_bands"].is_array())) return;
  for (const json& b : pd["amplitude_bands"]) {
    AmplitudeDamping a;
    a.amplitude_min = json_number(b, "amplitude_min");
    a.amplitude_max = json_number(b, "amplitude_max");
    a.amplitude = 0.5 * (a.amplitude_min + a.amplitude_max);
    a.zeta = json_number(b, "zeta");
    a.zeta_std = json_number(b, "zeta_std");
    if (std::isfinite(a.amplitude) && std::isfinite(a.zeta)) md->damping.push_back(a);
  }
  md->damping_source = md->damping.empty() ? "" : "amplitude bands";
}

void read_modes(ReportData* d) {
  const json& id = d->id;
  if (!(id.is_object() && id.contains("modes") && id["modes"].is_array())) return;
  for (const json& m : id["modes"]) {
    Mode md;
    md.f = json_number(m, "f_hz");
    md.f_std = json_number(m, "f_std_hz");
    md.zeta = json_number(m, "zeta");
    md.zeta_std = json_number(m, "zeta_std");
    md.delta = json_number(m, "log_decrement");
    md.sigma = json_number(m, "decay_rate_per_s");
    if (!std::isfinite(md.sigma) && std::isfinite(md.zeta)) md.sigma = md.zeta * 2 * M_PI * md.f;
    if (m.contains("peaks") && m["peaks"].is_array())
      for (const json& p : m["peaks"]) {
        if (p.is_object() && std::isfinite(json_number(p, "t_s")) && std::isfinite(json_number(p, "amplitude")))
          md.peaks.push_back({json_number(p, "t_s"), json_number(p, "amplitude")});
        else if (p.is_array() && p.size() >= 2 && p[0].is_number() && p[1].is_number())
          md.peaks.push_back({p[0].get<double>(), p[1].get<double>()});
      }
    const double order = json_number(m, "harmonic_order");
    if (std::isfinite(order) && order >= 2) md.harmonic_order = static_cast<int>(std::lround(order));
    md.possible_harmonic = m.contains("possible_harmonic") && m["possible_harmonic"] == true;
    read_amplitude_damping(m, &md);
    d->modes.push_back(md);
  }
  int number = 0;
  for (Mode& md : d->modes) md.number = md.harmonic() ? 0 : ++number;
  if (!d->modes.empty()) d->f1 = d->modes[0].f;
}

// identify.json's free decays; an entry without a finite span (start_s <= end_s) is left out.
void read_segments(ReportData* d) {
  const json& id = d->id;
  if (!(id.is_object() && id.contains("segments") && id["segments"].is_array())) return;
  const auto text = [](const json& j, const char* key) { return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : ""; };
  for (const json& j : id["segments"]) {
    if (!j.is_object()) continue;
    Segment s{json_number(j, "start_s"), json_number(j, "end_s"), text(j, "start"), text(j, "end"),
              j.contains("headline") && j["headline"] == true};
    if (std::isfinite(s.start_s) && std::isfinite(s.end_s) && s.start_s <= s.end_s) d->segments.push_back(s);
  }
}

}  // namespace

ReportData read_report_data(const ReportInput& in) {
  ReportData d;
  d.stages = in.stages;
  read_stage(&d, "track", in.track_csv, [&](const std::string& f) { d.track = read_track_csv(f); });
  read_stage(&d, "identify", in.identify_json, [&](const std::string& f) { d.id = read_json_file(f); });
  read_stage(&d, "fit", in.fit_json, [&](const std::string& f) { d.fit = read_json_file(f); });
  read_trace(&d, in.trace_csv);
  if (d.id.is_object() && d.id.contains("signal") && d.id["signal"].is_string())
    d.signal_name = d.id["signal"].get<std::string>();
  else if (d.track && !has_finite(*d.track, "y_m") && has_finite(*d.track, "v_px"))
    d.signal_name = "v_px";  // an uncalibrated track
  d.unit = signal_unit(d.signal_name);
  d.warnings = read_warnings(d.id, "identify");
  const std::vector<Warning> fw = read_warnings(d.fit, "fit");
  d.warnings.insert(d.warnings.end(), fw.begin(), fw.end());
  d.id_trust = read_trust(d.id);
  d.fit_trust = read_trust(d.fit);
  if (!d.id_trust.trusted) stage_note(&d.stages, "identify", "untrusted", d.id_trust.reason);
  if (!d.fit_trust.trusted) stage_note(&d.stages, "fit", "untrusted", d.fit_trust.reason);
  read_track_signals(&d);
  read_modes(&d);
  read_segments(&d);
  if (d.fit.is_object()) {
    if (d.fit.contains("model") && d.fit["model"] == "plate") d.plate = true;
    if (json_number(d.fit, "dimensions") == 3) d.plate = true;
  }
  return d;
}

}  // namespace flexid::app::report
