// The report's HTML page around its tables and figures.
#include "report/report_page.h"

#include <filesystem>
#include <sstream>

#include "report/experiment_section.h"
#include "report/html_text.h"
#include "report/report_warnings.h"

namespace flexid::app::report {

namespace {

const char* const kStyle =
    "body{font-family:sans-serif;margin:24px auto;max-width:1000px;color:#222}\n"
    "h1{font-size:22px}h2{font-size:17px;margin-top:28px;border-bottom:1px solid #ccc}\n"
    "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;padding:3px 9px;text-align:left}\n"
    "tr.failed td{background:#fde2e2}tr.failed td.state{color:#b00000;font-weight:bold}\n"
    "tr.notrun td{color:#888}tr.ok td.state{color:#176117}\n"
    "tr.untrusted td{background:#fff1d6}tr.untrusted td.state{color:#a65f00;font-weight:bold}\n"
    ".wnote{display:block;font-size:12px;padding:2px 6px;margin:2px 0;border-left:4px solid}\n"
    ".wnote.warning{background:#fff6d6;border-color:#e0b000;color:#5c4500}\n"
    ".wnote.untrusted{background:#fde2e2;border-color:#c00000;color:#8b0000;font-weight:bold}\n"
    "td.untrusted{background:#fde2e2;color:#8b0000}.result-notes{margin:6px 0}\n"
    ".experiment td:first-child{color:#444}h3{font-size:14px;margin:14px 0 4px 0}\n"
    ".fig{margin:12px 0 26px 0}.caption{font-size:13px;color:#444;margin:4px 0}\n"
    ".note{background:#fff6d6;padding:6px 10px;border-left:4px solid #e0b000;margin:6px 0;font-size:13px}\n"
    "img.png-figure{max-width:100%;border:1px solid #ddd}\n"
    "#script-errors{color:#b00000;white-space:pre-wrap}\n"
    "body.only .fig{display:none}body.only .fig.shown{display:block}body.only .text{display:none}\n";

// Renders every spec into its element; the body's data attributes tell a test what happened.
const char* const kRender =
    "(function(){\n"
    "  const errors = [];\n"
    "  const show = () => { document.getElementById('script-errors').textContent = errors.join('\\n');\n"
    "    document.body.dataset.scriptErrors = String(errors.length); };\n"
    "  window.addEventListener('error', e => { errors.push('script error: ' + e.message); show(); });\n"
    "  const only = new URLSearchParams(location.search).get('only');\n"
    "  if (only) { document.body.classList.add('only'); const b = document.getElementById('box-' + only);\n"
    "    if (b) b.classList.add('shown'); }\n"
    "  // What a reader sees of the tables (for a browser test): each noted row's label, its extent, its\n"
    "  // first note's extent, width, visibility and background; each stage's state text and colour.\n"
    "  function describe_tables() {\n"
    "    const px = r => [Math.round(r.top + scrollY), Math.round(r.bottom + scrollY)].join('|');\n"
    "    document.body.dataset.notedRows = Array.from(document.querySelectorAll('table.params tr.noted')).map(tr => {\n"
    "      const n = tr.querySelector('.wnote'), s = getComputedStyle(n), q = n.getBoundingClientRect();\n"
    "      return [tr.cells[0].textContent, px(tr.getBoundingClientRect()), px(q), Math.round(q.width), s.visibility,\n"
    "              s.backgroundColor.replace(/ /g, '')].join('|'); }).join(';');\n"
    "    document.body.dataset.stageStates = Array.from(document.querySelectorAll('table.stages tr[data-stage]')).map(tr => {\n"
    "      const c = tr.querySelector('td.state');\n"
    "      return [tr.dataset.stage, c.textContent, getComputedStyle(c).color.replace(/ /g, '')].join('|'); }).join(';');\n"
    "  }\n"
    "  async function main() {\n"
    "    describe_tables();\n"
    "    let rendered = 0;\n"
    "    const ids = Object.keys(FLEXID_SPECS);\n"
    "    document.body.dataset.plotsExpected = String(ids.length);\n"
    "    if (typeof vega === 'undefined' || typeof vegaLite === 'undefined') {\n"
    "      if (!FLEXID_PNG_FALLBACK) errors.push('the charting library is not in this page');\n"
    "      show(); document.body.dataset.plotsRendered = '0';\n"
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
    "})();\n";

// The specs as a script literal ("</" escaped so that no spec ends the script element).
std::string specs_literal(const std::vector<Figure>& figs) {
  nlohmann::json specs = nlohmann::json::object();
  for (const Figure& f : figs) specs[f.id] = f.spec;
  std::string text = specs.dump();
  for (size_t pos = 0; (pos = text.find("</", pos)) != std::string::npos; pos += 3) text.replace(pos, 2, "<\\/");
  return text;
}

// One figure's box: heading, the element the script renders into (or, without the library, its
// PNG inlined), caption and a link to the PNG.
std::string figure_box(const Figure& f, const std::filesystem::path& dir, bool png_fallback) {
  std::ostringstream h;
  h << "<div class=\"fig\" id=\"box-" << f.id << "\"><h2>" << html_escape(f.title) << "</h2>\n<div id=\"" << f.id
    << "\" class=\"plot\"></div>\n";
  if (png_fallback) {
    const std::string uri = png_data_uri((dir / f.png).string());
    if (uri.empty())
      h << "<div class=\"note\">No PNG copy of this figure (see the notes above).</div>\n";
    else
      h << "<img class=\"png-figure\" alt=\"" << html_escape(f.title) << "\" src=\"" << uri << "\">\n";
  }
  h << "<p class=\"caption\">" << html_escape(f.caption);
  if (!f.warnings.empty()) h << "</p>\n<p class=\"caption warnings\">" << warning_notes(f.warnings);
  h << " PNG: <a href=\"figures/" << f.png << "\">figures/"
    << f.png << "</a></p></div>\n";
  return h.str();
}

}  // namespace

std::string report_page(const ReportInput& in, const ReportData& d, const FigureSet& figures,
                        const std::vector<std::string>& notes) {
  const ChartLibrary& lib = in.charts;
  const bool png_fallback = lib.script.empty();
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" << html_escape(in.title)
    << "</title>\n<style>\n" << kStyle << "</style>\n</head>\n<body>\n<div class=\"text\"><h1>"
    << html_escape(in.title) << "</h1>\n";
  if (!in.video.empty()) h << "<p>Footage: <code>" << html_escape(in.video) << "</code></p>\n";
  h << "<h2>Stages</h2>\n"
    << stage_table(d.stages) << "<h2>Parameters</h2>\n"
    << parameter_table(d, in.truth, in.truth_source) << uncertainty_table(d) << experiment_section(in, d);
  if (png_fallback)
    h << "<div class=\"note\">Interactive figures unavailable: "
      << html_escape(lib.problem.empty() ? "the charting library is empty" : lib.problem)
      << ". The figures below are their PNG copies (also in figures/).</div>\n";
  for (const std::string& n : notes) h << "<div class=\"note\">" << html_escape(n) << "</div>\n";
  h << "<pre id=\"script-errors\"></pre>\n<p class=\"caption\">"
    << (png_fallback ? "" : "Drag to pan, wheel to zoom, double-click to reset. ")
    << "PNG copies for a paper are beside this page in figures/.</p></div>\n";
  for (const Figure& f : figures.figures) h << figure_box(f, figures.dir, png_fallback);
  h << "<div class=\"text\"><h2>About</h2><p class=\"caption\">Made by flexid; interactive figures by "
    << html_escape(lib.names.empty() ? "(none)" : lib.names)
    << " (BSD-3-Clause), inlined below with their licences.</p></div>\n"
    << "<!--\n" << html_escape(lib.licences) << "\n-->\n";
  h << "<script>\n" << lib.script << "\n</script>\n";
  h << "<script>\nconst FLEXID_SPECS = " << specs_literal(figures.figures) << ";\nconst FLEXID_PNG_FALLBACK = "
    << (png_fallback ? "true" : "false") << ";\n" << kRender << "</script>\n</body></html>\n";
  return h.str();
}

}  // namespace flexid::app::report
