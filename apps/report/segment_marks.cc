#include "report/segment_marks.h"

#include <cstdio>

#include "report/vega_spec.h"

namespace flexid::app::report {

using json = nlohmann::json;

namespace {
// A start green, an end red; its cause tells which end (the legend names it).
const char* colour_of(const std::string& label) { return label.rfind("start", 0) == 0 ? "#2ca02c" : "#d62728"; }
}  // namespace

std::string segment_mark_label(const std::string& which, const std::string& cause) {
  return which + ": " + (cause.empty() ? std::string("unknown") : cause);
}

json segment_layers(const std::vector<Segment>& segments) {
  if (segments.empty()) return json::array();
  json spans = json::array(), rules = json::array(), domain = json::array(), range = json::array();
  const auto add_label = [&](const std::string& l) {
    for (const auto& d : domain)
      if (d == l) return;
    domain.push_back(l);
    range.push_back(colour_of(l));
  };
  for (size_t k = 0; k < segments.size(); ++k) {
    const Segment& s = segments[k];
    const std::string name = "free decay " + std::to_string(k + 1) + (s.headline ? " (the result's)" : "");
    spans.push_back({{"t0", s.start_s}, {"t1", s.end_s}, {"segment", name}, {"start", s.start}, {"end", s.end}});
    const std::string a = segment_mark_label("start", s.start), b = segment_mark_label("end", s.end);
    rules.push_back({{"t", s.start_s}, {"mark", a}, {"segment", name}});
    rules.push_back({{"t", s.end_s}, {"mark", b}, {"segment", name}});
    add_label(a);
    add_label(b);
  }
  json rect = {{"data", {{"values", spans}}},
               {"mark", {{"type", "rect"}, {"color", "#888888"}, {"opacity", 0.12}}},
               {"encoding",
                {{"x", {{"field", "t0"}, {"type", "quantitative"}}},
                 {"x2", {{"field", "t1"}}},
                 {"tooltip", {{{"field", "segment"}}, {{"field", "start"}}, {{"field", "end"}}}}}}};
  json rule = {{"data", {{"values", rules}}},
               {"mark", {{"type", "rule"}, {"strokeWidth", 1.5}}},
               {"encoding",
                {{"x", {{"field", "t"}, {"type", "quantitative"}}},
                 {"color", {{"field", "mark"}, {"type", "nominal"}, {"title", "free decays (identify)"},
                            {"scale", {{"domain", domain}, {"range", range}}}}},
                 {"tooltip", {{{"field", "segment"}}, {{"field", "mark"}}, {{"field", "t"}, {"format", ".4f"}}}}}}};
  return json::array({rect, rule});
}

std::string segment_gnuplot(const std::vector<Segment>& segments) {
  std::string g;
  char b[400];
  for (size_t k = 0; k < segments.size(); ++k) {
    const Segment& s = segments[k];
    std::snprintf(b, sizeof b,
                  "set object %zu rect from %.9g, graph 0 to %.9g, graph 1 behind fc rgb '#888888' fs transparent solid 0.12 noborder\n"
                  "set arrow from %.9g, graph 0 to %.9g, graph 1 nohead lc rgb '#2ca02c' lw 1.5\n"
                  "set arrow from %.9g, graph 0 to %.9g, graph 1 nohead lc rgb '#d62728' lw 1.5 dt 2\n",
                  k + 1, s.start_s, s.end_s, s.start_s, s.start_s, s.end_s, s.end_s);
    g += b;
    // The causes as labels beside the lines (gnuplot's key names the plotted series only); the
    // text is identify.json's, so nothing in it may end the string or call a shell.
    const auto quoted = [](std::string t) {
      for (char& c : t)
        if (c == '"' || c == '\\' || c == '`' || static_cast<unsigned char>(c) < 0x20) c = ' ';  // gnuplot runs `...`
      return t;
    };
    std::snprintf(b, sizeof b, "set label \"%s\" at %.9g, graph 0.96 left offset 0.4,0 tc rgb '#2ca02c' font ',9'\n"
                  "set label \"%s\" at %.9g, graph 0.04 right offset -0.4,0 tc rgb '#d62728' font ',9'\n",
                  quoted(segment_mark_label("start", s.start)).c_str(), s.start_s, quoted(segment_mark_label("end", s.end)).c_str(),
                  s.end_s);
    g += b;
  }
  return g;
}

}  // namespace flexid::app::report
