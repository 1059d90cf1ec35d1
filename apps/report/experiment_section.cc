#include "report/experiment_section.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "calibration_yaml.h"
#include "experiment_yaml.h"
#include "report/footage_facts.h"
#include "report/html_text.h"

namespace flexid::app::report {

namespace {

using Rows = std::vector<std::pair<std::string, std::string>>;

std::string num(double v, const std::string& unit) { return fmt(v, 6) + (unit.empty() ? "" : " " + unit); }

template <class V>
std::string vec(const V& v, const std::string& unit) {
  std::string s = "(";
  for (int i = 0; i < static_cast<int>(v.size()); ++i) s += (i ? ", " : "") + fmt(v[i], 6);
  return s + ")" + (unit.empty() ? "" : " " + unit);
}

std::string table(const std::string& title, const Rows& rows, const std::string& part) {
  std::ostringstream h;
  h << "<h3>" << title << "</h3>\n<table class=\"experiment\" data-part=\"" << part << "\"><tbody>\n";
  for (const auto& r : rows) h << "<tr><td>" << r.first << "</td><td>" << r.second << "</td></tr>\n";
  h << "</tbody></table>\n";
  return h.str();
}

void beam_rows(const ancf::CantileverSpec& b, Rows* r) {
  r->push_back({"structure", "beam (ANCF cantilever)"});
  r->push_back({"length", num(b.length_m, "m")});
  if (b.section.shape == ancf::CrossSection::Shape::kCircle)
    r->push_back({"cross section", "circle, diameter " + num(b.section.diameter_m, "m")});
  else
    r->push_back({"cross section", "rectangle, width " + num(b.section.width_m, "m") + ", thickness " +
                                       num(b.section.thickness_m, "m")});
  r->push_back({"elements", std::to_string(b.elements)});
  r->push_back({"density", num(b.density_kg_m3, "kg/m&sup3;")});
  r->push_back({"E (start value)", num(b.youngs_modulus_pa, "Pa")});
  if (b.tip_body)
    r->push_back({"tip body", "mass " + num(b.tip_body->mass_kg, "kg") + ", centre of mass offset (t, n) " +
                                  vec(b.tip_body->com_offset_m, "m") + ", inertia " +
                                  num(b.tip_body->inertia_kg_m2, "kg m&sup2;")});
  else
    r->push_back({"tip body", "none"});
  r->push_back({"marker offset (t, n)", vec(b.marker_offset_m, "m")});
  r->push_back({"gravity", vec(b.gravity_m_s2, "m/s&sup2;")});
  if (b.clamp_angle_rad != 0.0) r->push_back({"clamp angle", num(b.clamp_angle_rad * 180.0 / M_PI, "deg")});
}

void plate_rows(const ancf::PlateSpec& p, Rows* r) {
  r->push_back({"structure", "plate (ANCF)"});
  r->push_back({"length, width, thickness", num(p.length_m, "m") + ", " + num(p.width_m, "m") + ", " +
                                                num(p.thickness_m, "m")});
  r->push_back({"elements", std::to_string(p.elements_x) + " x " + std::to_string(p.elements_y)});
  r->push_back({"density", num(p.density_kg_m3, "kg/m&sup3;")});
  r->push_back({"E11 (start value), E22, E12", num(p.material.E11_pa, "Pa") + ", " + num(p.material.E22_pa, "Pa") +
                                                  ", " + num(p.material.E12_pa, "Pa")});
  r->push_back({"&nu;12", fmt(p.material.nu12, 6)});
  if (p.tip_body) {
    const Eigen::Matrix3d& J = p.tip_body->inertia_kg_m2;
    r->push_back({"tip body", "mass " + num(p.tip_body->mass_kg, "kg") + ", attachment " +
                                  num(p.tip_body->attachment_m, "m") + ", centre of mass offset (t, n, w) " +
                                  vec(p.tip_body->com_offset_m, "m") + ", inertia diagonal " +
                                  vec(Eigen::Vector3d(J.diagonal()), "kg m&sup2;")});
  } else {
    r->push_back({"tip body", "none"});
  }
  r->push_back({"marker", "attachment " + num(p.marker_attachment_m, "m") + ", offset (t, n, w) " +
                              vec(p.marker_offset_m, "m")});
  r->push_back({"gravity", vec(p.gravity_m_s2, "m/s&sup2;")});
}

template <class E>
void simulation_rows(const E& e, Rows* r) {
  const auto& d = e.structure.damping;
  r->push_back({"damping (start values)", "&alpha; " + num(d.alpha_per_s, "1/s") + ", &beta; " + num(d.beta_s, "s")});
  const auto& ic = e.initial;
  std::string start = "straight, at rest, released at t = 0";
  if (ic.shape == ancf::InitialShape::kStaticTipForce)
    start = "static under the tip force " + vec(ic.tip_force_n, "N") + ", released at t = 0";
  else if (ic.shape == ancf::InitialShape::kTipVelocity)
    start = "the gravity equilibrium, the tip set moving at " + vec(ic.tip_velocity_m_s, "m/s");
  r->push_back({"initial condition", start});
  r->push_back({"simulation", "duration " + num(e.simulation.duration_s, "s") + ", step " +
                                  num(e.simulation.integrator.step_s, "s")});
}

std::string structure_part(const ReportInput& in) {
  Rows r;
  if (in.experiment_yaml.empty()) return table("Structure", {{"experiment", "not given"}}, "structure");
  r.push_back({"experiment", "<code>" + html_escape(in.experiment_yaml) + "</code>"});
  try {
    const ExperimentFile ex = read_experiment_file(in.experiment_yaml);
    if (!ex.description.empty()) r.push_back({"description", html_escape(ex.description)});
    if (const auto* b = std::get_if<ancf::BeamExperiment>(&ex.experiment)) {
      beam_rows(b->structure, &r);
      simulation_rows(*b, &r);
    } else {
      const auto& p = std::get<ancf::PlateExperiment>(ex.experiment);
      plate_rows(p.structure, &r);
      simulation_rows(p, &r);
    }
  } catch (const std::exception& e) {
    r.push_back({"problem", "cannot be read: " + html_escape(e.what())});
  }
  return table("Structure", r, "structure");
}

std::string footage_part(const ReportInput& in, const ReportData& d) {
  const FootageFacts& f = in.footage;
  Rows r;
  if (f.file.empty()) return table("Footage", {{"footage", "not given"}}, "footage");
  r.push_back({in.video2.empty() ? "file" : "file (camera 1)", "<code>" + html_escape(f.file) + "</code>"});
  if (!in.video2.empty()) r.push_back({"file (camera 2)", "<code>" + html_escape(in.video2) + "</code>"});
  if (!f.problem.empty()) {
    r.push_back({"problem", "cannot be opened: " + html_escape(f.problem)});
  } else {
    r.push_back({"format", html_escape(f.format)});
    r.push_back({"image size", f.width > 0 ? std::to_string(f.width) + " x " + std::to_string(f.height) + " px" : "unknown"});
    r.push_back({"frames (the file's header)", f.frames >= 0 ? std::to_string(f.frames) : "not announced"});
  }
  if (d.track) r.push_back({"frames tracked", std::to_string(d.stats.frames)});
  r.push_back({"frame rate used", html_escape(frame_rate_used(f))});
  return table("Footage", r, "footage");
}

void camera_rows(const tracker::PerspectiveCamera& c, size_t k, Rows* r) {
  const std::string name = "camera " + std::to_string(k + 1) + (c.name.empty() ? "" : " (" + html_escape(c.name) + ")");
  const cv::Point3d o = c.centre_m();
  r->push_back({name + ": focal length (fx, fy)", vec(std::vector<double>{c.camera_matrix(0, 0), c.camera_matrix(1, 1)}, "px")});
  r->push_back({name + ": image size", c.image_size.width > 0 ? std::to_string(c.image_size.width) + " x " +
                                                                   std::to_string(c.image_size.height) + " px"
                                                             : "not given"});
  r->push_back({name + ": position", vec(std::vector<double>{o.x, o.y, o.z}, "m")});
  r->push_back({name + ": distortion coefficients", std::to_string(c.dist_coeffs.size())});
}

// A stereo pair's geometry: the distance between the camera centres and the angle between the
// optical axes (depth is measured to about distance / baseline times the lateral error).
void pair_rows(const tracker::PerspectiveCamera& c1, const tracker::PerspectiveCamera& c2, Rows* r) {
  const double baseline = cv::norm(c1.centre_m() - c2.centre_m());
  const cv::Vec3d a1(c1.rotation(2, 0), c1.rotation(2, 1), c1.rotation(2, 2)), a2(c2.rotation(2, 0), c2.rotation(2, 1), c2.rotation(2, 2));
  const double angle = std::acos(std::clamp(a1.dot(a2), -1.0, 1.0)) * 180.0 / M_PI;
  r->push_back({"stereo baseline (camera centres' distance)", num(baseline, "m")});
  r->push_back({"angle between the optical axes", num(angle, "deg")});
}

std::string calibration_part(const ReportInput& in) {
  Rows r;
  if (in.calibration_yaml.empty()) return table("Calibration", {{"calibration", "not given"}}, "calibration");
  r.push_back({"file", "<code>" + html_escape(in.calibration_yaml) + "</code>"});
  try {
    const tracker::CameraCalibration c = read_calibration(in.calibration_yaml);
    if (c.is_perspective()) {
      r.push_back({"form", "perspective, " + std::to_string(c.cameras.size()) + " camera(s)"});
      for (size_t k = 0; k < c.cameras.size(); ++k) camera_rows(c.cameras[k], k, &r);
      if (c.cameras.size() == 2) pair_rows(c.cameras[0], c.cameras[1], &r);
    } else {
      const tracker::PlanarCalibration& p = c.planar;
      r.push_back({"form", std::string("planar") + (c.lens ? ", with a lens model" : "")});
      r.push_back({"origin", vec(std::vector<double>{p.origin_px.x, p.origin_px.y}, "px")});
      r.push_back({"scale", num(p.metres_per_px, "m/px") + " (" + fmt(1e3 * p.metres_per_px, 6) + " mm/px)"});
      r.push_back({"x axis angle", num(p.x_axis_deg, "deg")});
    }
    if (c.reprojection_rms_px)
      r.push_back({"reprojection RMS", num(*c.reprojection_rms_px, "px")});
    else if (c.cameras.size() == 2)
      r.push_back({"reprojection RMS", "not in the file (reprojection_rms_px: written by flexid calibrate --stereo)"});
  } catch (const std::exception& e) {
    r.push_back({"problem", "cannot be read: " + html_escape(e.what())});
  }
  return table("Calibration", r, "calibration");
}

std::string provenance_part(const ReportInput& in) {
  const Provenance& p = in.provenance;
  Rows r;
  r.push_back({"flexid version", html_escape(p.version.empty() ? "unknown" : p.version)});
  r.push_back({"made by", p.command_line.empty() ? "not recorded" : "<code>" + html_escape(p.command_line) + "</code>"});
  r.push_back({"how to reproduce",
               p.reproduce.empty() ? "not enough known: the footage, the experiment and the calibration are needed"
                                   : "<code>" + html_escape(p.reproduce) + "</code>"});
  return table("Provenance", r, "provenance");
}

}  // namespace

std::string experiment_section(const ReportInput& in, const ReportData& d) {
  return "<h2>Experiment</h2>\n" + structure_part(in) + footage_part(in, d) + calibration_part(in) +
         provenance_part(in);
}

}  // namespace flexid::app::report
