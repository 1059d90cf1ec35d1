// Paper Fig. 6: the shapes (ReportInput::shapes, already in pixels) over the footage's first frame,
// with the tracked marker circled at those instants; the PNG drawn with OpenCV.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "flexid/tracker/footage.h"
#include "flexid/tracker/footage_io.h"
#include "report/figures.h"
#include "report/html_text.h"
#include "report/vega_spec.h"

namespace flexid::app::report {

using json = nlohmann::json;

namespace {

// The footage's first frame as 8-bit BGR; empty when there is none or it cannot be read.
cv::Mat first_frame(const std::string& video) {
  cv::Mat frame;
  if (video.empty()) return frame;
  try {
    tracker::FootageOptions o;
    o.fps_override = 1.0;  // only the first frame is read: an image folder needs no rate for that
    const std::unique_ptr<tracker::FootageReader> r = tracker::open_footage(video, o);
    if (!r->read(frame) || frame.empty()) return cv::Mat();
    if (frame.depth() == CV_16U) {
      const int bits = std::clamp(r->info().bit_depth, 1, 16);
      frame.convertTo(frame, CV_8U, 255.0 / ((1 << bits) - 1));
    }
    if (frame.channels() == 1) cv::cvtColor(frame, frame, cv::COLOR_GRAY2BGR);
  } catch (const std::exception&) {
    return cv::Mat();
  }
  return frame;
}

// The tracked marker at the frame nearest each instant, when the track has pixels.
json marker_points(const ReportData& d, const std::vector<ShapeOverlay>& shapes) {
  json pts = json::array();
  if (!d.track || !d.track->has("u_px") || !d.track->has("v_px")) return pts;
  const auto& tt = d.track->column("t_s");
  for (const ShapeOverlay& s : shapes) {
    size_t best = 0;
    for (size_t i = 0; i < tt.size(); ++i)
      if (std::abs(tt[i] - s.t_s) < std::abs(tt[best] - s.t_s)) best = i;
    const double u = d.track->column("u_px")[best], v = d.track->column("v_px")[best];
    if (std::isfinite(u) && std::isfinite(v)) pts.push_back({{"u", u}, {"v", v}, {"instant", s.label}});
  }
  return pts;
}

cv::Mat draw_overlay(const cv::Mat& frame, const ShapeOverlays& shapes, const json& pts) {
  cv::Mat over = frame.clone();
  const size_t n = shapes.instants.size();
  for (size_t k = 0; k < n; ++k) {
    const double h = 240.0 * k / n;  // OpenCV hue 0..180
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(h / 2, 220, 230)), bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
    for (const auto& line : shapes.instants[k].polylines_px) {
      std::vector<cv::Point> ip;
      for (const auto& q : line) ip.emplace_back(cvRound(q.x * 16), cvRound(q.y * 16));
      cv::polylines(over, ip, false, cv::Scalar(c[0], c[1], c[2]), 2, cv::LINE_AA, 4);
    }
  }
  for (const json& q : pts)
    cv::circle(over, {cvRound(q["u"].get<double>() * 16), cvRound(q["v"].get<double>() * 16)}, 4 * 16,
               cv::Scalar(0, 0, 255), 1, cv::LINE_AA, 4);
  // The description along the bottom, wrapped to the frame's width.
  std::vector<std::string> lines(1);
  std::istringstream words(shapes.description);
  for (std::string w; words >> w;) {
    const std::string longer = lines.back().empty() ? w : lines.back() + " " + w;
    int base = 0;
    if (!lines.back().empty() && cv::getTextSize(longer, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &base).width > over.cols - 16)
      lines.push_back(w);
    else
      lines.back() = longer;
  }
  for (size_t i = 0; i < lines.size(); ++i)
    cv::putText(over, lines[i], {8, over.rows - 10 - 16 * static_cast<int>(lines.size() - 1 - i)},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return over;
}

json shapes_spec(const cv::Mat& frame, const ShapeOverlays& shapes, const json& pts) {
  const int W = frame.cols, H = frame.rows;
  json rows = json::array();
  for (const ShapeOverlay& s : shapes.instants)
    for (size_t part = 0; part < s.polylines_px.size(); ++part)
      for (size_t i = 0; i < s.polylines_px[part].size(); ++i)
        rows.push_back({{"u", s.polylines_px[part][i].x}, {"v", s.polylines_px[part][i].y}, {"i", i},
                        {"part", part}, {"instant", s.label}});
  const std::vector<unsigned char> buf = tracker::footage_codecs().encode_image(".png", frame);
  json spec = base_spec(W, H);
  spec["autosize"] = {{"type", "none"}, {"contains", "padding"}};
  spec["padding"] = {{"left", 45}, {"top", 10}, {"right", 110}, {"bottom", 40}};
  const json xs = {{"domain", {-0.5, W - 0.5}}, {"nice", false}, {"zero", false}};
  const json ys = {{"domain", {H - 0.5, -0.5}}, {"nice", false}, {"zero", false}};
  json u = quantitative("u"), v = quantitative("v");
  u["scale"] = xs;
  v["scale"] = ys;
  json layers = json::array();
  json ut = u, vt = v;
  ut["title"] = "u [px]";
  vt["title"] = "v [px]";
  layers.push_back({{"data", {{"values", json::array({{{"u", -0.5}, {"v", -0.5}}})}}},
                    {"mark", {{"type", "image"}, {"width", W}, {"height", H}, {"align", "left"}, {"baseline", "top"},
                              {"aspect", false}}},
                    {"encoding", {{"x", ut}, {"y", vt}, {"url", {{"value", "data:image/png;base64," + base64(buf)}}}}}});
  layers.push_back({{"data", {{"values", rows}}},
                    {"mark", {{"type", "line"}, {"strokeWidth", 2}}},
                    {"params", zoom_param()},
                    {"encoding",
                     {{"x", u},
                      {"y", v},
                      {"order", quantitative("i")},
                      {"detail", {{"field", "part"}, {"type", "nominal"}}},
                      {"color", {{"field", "instant"}, {"type", "nominal"}, {"scale", {{"scheme", "turbo"}}}}},
                      {"tooltip", {{"field", "instant"}}}}}});
  if (!pts.empty())
    layers.push_back({{"data", {{"values", pts}}},
                      {"mark", {{"type", "point"}, {"shape", "circle"}, {"size", 80}, {"color", "#ff2020"}}},
                      {"encoding", {{"x", u}, {"y", v}, {"tooltip", {{"field", "instant"}}}}}});
  spec["layer"] = layers;
  return spec;
}

void shapes_figure(const ReportData& d, const ShapeOverlays& shapes, const std::string& video, FigureSet* out) {
  cv::Mat frame = first_frame(video);
  if (frame.empty()) {
    double umax = 0, vmax = 0;
    for (const ShapeOverlay& s : shapes.instants)
      for (const auto& line : s.polylines_px)
        for (const auto& q : line) {
          umax = std::max(umax, q.x);
          vmax = std::max(vmax, q.y);
        }
    frame = cv::Mat(static_cast<int>(vmax + 40), static_cast<int>(umax + 40), CV_8UC3, cv::Scalar(255, 255, 255));
    out->notes.push_back("Fig. 6: the footage's first frame could not be read; shapes drawn on white");
  }
  const json pts = marker_points(d, shapes.instants);
  const std::string png = (out->dir / "fig6_shapes.png").string();
  if (tracker::footage_codecs().write_image(png, draw_overlay(frame, shapes, pts), -1)) out->pngs.push_back(png);
  std::string caption = shapes.description;
  if (!caption.empty()) caption[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(caption[0])));
  out->figures.push_back({"fig-shapes", std::string(d.plate ? "Plate" : "Beam") + " shapes over the first frame (paper Fig. 6)",
                          caption + ", drawn over the footage's first frame; circles: the tracked marker at those "
                                    "instants.",
                          "fig6_shapes.png", shapes_spec(frame, shapes, pts)});
}

}  // namespace

void add_shapes_figure(const ReportData& d, const ShapeOverlays& shapes, const std::string& video, FigureSet* out) {
  if (shapes.instants.empty()) {
    if (!shapes.problem.empty()) out->notes.push_back("Fig. 6 (shapes over the first frame): " + shapes.problem);
    return;
  }
  try {
    shapes_figure(d, shapes, video, out);
  } catch (const std::exception& e) {
    out->notes.push_back(std::string("Fig. 6 (shapes over the first frame): ") + e.what());
  }
}

}  // namespace flexid::app::report
