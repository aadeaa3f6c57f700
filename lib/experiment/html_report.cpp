#include "experiment/html_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace imaginav::experiment {

namespace {

std::string Escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Number(double v, int digits) {
  if (std::isnan(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// A percentage cell with its value for sorting.
std::string Cell(double v, double scale, int digits, const char* unit) {
  if (std::isnan(v)) return "<td data-v=\"\"></td>";
  return "<td data-v=\"" + Number(v, 6) + "\">" + Number(v * scale, digits) + unit + "</td>";
}

const char* const kStyle = R"(<style>
body { font-family: sans-serif; max-width: 1200px; margin: 0 auto; padding: 1em; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 1.5em; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 2px 6px; text-align: right; }
th { background: #eee; } td:first-child, th:first-child { text-align: left; }
table.sortable th { cursor: pointer; }
figure { display: inline-block; vertical-align: top; width: 46%; margin: 0.5em 1%; }
figure img { width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; }
.gallery figure { width: 30%; }
.wide { overflow-x: auto; max-width: 100%; }
@media print { .wide table { font-size: 0.6em; } }
pre { background: #f6f6f6; padding: 0.5em; font-size: 0.8em; overflow-x: auto; }
code { background: #f0f0f0; padding: 0 2px; }
@media print { figure, tr { page-break-inside: avoid; } table.sortable th { cursor: auto; } }
</style>
)";

// Sorts a table by the clicked column (numbers by data-v), and reports whether every image
// loaded in #report-status.
const char* const kScript = R"(<script>
document.querySelectorAll("table.sortable th").forEach(function (th, col) {
  th.addEventListener("click", function () {
    var body = th.closest("table").tBodies[0], rows = Array.from(body.rows);
    var up = th.dataset.dir !== "up"; th.dataset.dir = up ? "up" : "down";
    rows.sort(function (a, b) {
      var x = a.cells[col], y = b.cells[col];
      var u = x.dataset.v !== undefined ? parseFloat(x.dataset.v) : x.textContent;
      var v = y.dataset.v !== undefined ? parseFloat(y.dataset.v) : y.textContent;
      if (typeof u === "number" && isNaN(u)) u = -Infinity;
      if (typeof v === "number" && isNaN(v)) v = -Infinity;
      return (u < v ? -1 : u > v ? 1 : 0) * (up ? 1 : -1);
    });
    rows.forEach(function (r) { body.appendChild(r); });
  });
});
window.addEventListener("load", function () {
  var images = Array.from(document.images);
  var broken = images.filter(function (i) { return !i.complete || i.naturalWidth === 0; });
  document.getElementById("report-status").textContent = broken.length === 0
      ? "images: all " + images.length + " loaded"
      : "images: " + broken.length + " of " + images.length + " did not load: " +
        broken.map(function (i) { return i.getAttribute("src"); }).join(", ");
});
</script>
)";

// A figure with its caption and, for a gnuplot PNG, links to its PDF and script beside it; an
// inlined one (`src` a data: URI) without links.
std::string FigureHtml(const HtmlFigure& f, const std::string& src) {
  std::string links;
  const std::string png = ".png";
  const bool inlined = src != f.file;
  if (inlined)
    return "<figure><img src=\"" + Escape(src) + "\" alt=\"" + Escape(f.caption) +
           "\"><figcaption>" + HtmlText(f.caption) + "</figcaption></figure>\n";
  if (f.file.size() > png.size() &&
      f.file.compare(f.file.size() - png.size(), png.size(), png) == 0) {
    const std::string stem = f.file.substr(0, f.file.size() - png.size());
    links = " (<a href=\"" + Escape(stem + ".pdf") + "\">PDF</a>, <a href=\"" +
            Escape(stem + ".gp") + "\">script</a>)";
  }
  return "<figure><a href=\"" + Escape(f.file) + "\"><img src=\"" + Escape(f.file) + "\" alt=\"" +
         Escape(f.caption) + "\"></a><figcaption>" + HtmlText(f.caption) + links +
         "</figcaption></figure>\n";
}

}  // namespace

std::string HtmlText(const std::string& text) {
  std::string out;
  bool code = false;
  size_t start = 0;
  for (size_t i = text.find('`'); i != std::string::npos; i = text.find('`', start)) {
    out += Escape(text.substr(start, i - start)) + (code ? "</code>" : "<code>");
    code = !code;
    start = i + 1;
  }
  out += Escape(text.substr(start));
  if (code) out += "</code>";  // an unmatched backtick: close the span
  return out;
}

std::string HtmlReport(const HtmlReportInput& in) {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                  Escape("Experiment " + in.name) + "</title>\n" + kStyle + "</head>\n<body>\n";
  h += "<h1>" + Escape("Experiment " + in.name) + "</h1>\n<ul>\n";
  for (const auto& f : in.facts) h += "<li>" + HtmlText(f) + "</li>\n";
  h += "</ul>\n";

  h += "<h2>Key metrics</h2>\n<p>" + HtmlText(in.cells_note) + "</p>\n<table>\n<tr><th>metric</th>";
  for (const auto& a : in.agents) h += "<th>" + Escape(a) + "</th>";
  h += "</tr>\n";
  for (size_t m = 0; m < in.metrics.size(); ++m) {
    h += "<tr><td>" + Escape(in.metrics[m]) + "</td>";
    for (size_t a = 0; a < in.agents.size(); ++a)
      h += "<td>" + Escape(m < in.cells.size() && a < in.cells[m].size() ? in.cells[m][a] : "") +
           "</td>";
    h += "</tr>\n";
  }
  h += "</table>\n";
  if (!in.significance.empty()) {
    h += "<p>Which paired differences are significant at p &lt; 0.05 (Wilcoxon's signed-rank test "
         "on the per-path means, two-sided, not corrected for the many comparisons):</p>\n<ul>\n";
    for (const auto& s : in.significance) h += "<li>" + HtmlText(s) + "</li>\n";
    h += "</ul>\n";
  }

  auto src = [&](const std::string& file) {
    const auto it = in.inline_images.find(file);
    return it == in.inline_images.end() ? file : it->second;
  };
  h += "<h2>Figures</h2>\n";
  for (const auto& f : in.figures) h += FigureHtml(f, src(f.file));

  h += "<h2>Per path</h2>\n<p>One row per map path; per agent the share of its seeds that "
       "reached the goal, the mean share of time under objects and the mean SPL. Click a column "
       "to sort.</p>\n<div class=\"wide\"><table class=\"sortable\">\n<thead><tr><th>map</th>"
       "<th>path</th>";
  for (const auto& a : in.agents)
    h += "<th>" + Escape(a) + " success</th><th>" + Escape(a) + " under</th><th>" + Escape(a) +
         " SPL</th>";
  h += "</tr></thead>\n<tbody>\n";
  for (const auto& r : in.paths) {
    h += "<tr><td>" + Escape(r.map) + "</td><td>" + Escape(r.path) + "</td>";
    for (size_t a = 0; a < in.agents.size(); ++a)
      h += Cell(a < r.success.size() ? r.success[a] : NAN, 100, 0, " %") +
           Cell(a < r.under.size() ? r.under[a] : NAN, 100, 1, " %") +
           Cell(a < r.spl.size() ? r.spl[a] : NAN, 1, 2, "");
    h += "</tr>\n";
  }
  h += "</tbody>\n</table></div>\n";

  h += "<h2>Failed or under-object episodes (" + std::to_string(in.gallery.size()) + ")</h2>\n";
  if (in.gallery.empty()) h += "<p>None: every episode reached its goal and stayed clear.</p>\n";
  if (!in.gallery.empty())
    h += "<p>Each with its end reason, time under objects and interventions, and its own "
         "trajectory cropped to where it drove (beyond the first " +
         std::to_string(std::count_if(in.gallery.begin(), in.gallery.end(),
                                      [](const HtmlEpisode& e) { return e.own_figure; })) +
         ", its map's path figure).</p>\n";
  h += "<div class=\"gallery\">\n";
  for (const auto& e : in.gallery) {
    const std::string image = "<img src=\"" + Escape(src(e.figure)) + "\" alt=\"" +
                              Escape(e.map + " " + e.path + ", " + e.agent) + "\">";
    h += "<figure>" +
         (src(e.figure) != e.figure ? image
                                    : "<a href=\"" + Escape(e.figure) + "\">" + image + "</a>") +
         "<figcaption><b>" + Escape(e.map + " " + e.path + ", " + e.agent + ", seed " + e.seed) +
         "</b>: " + Escape(e.reason) + ", " + Number(100.0 * e.under_share, 1) +
         " % under objects, " + std::to_string(e.recoveries) + " recoveries, " +
         std::to_string(e.keepouts) + " keep-out zones, " + std::to_string(e.fallback_plans) +
         " fallback plans. <a href=\"" + Escape(e.files) + "\">row</a>, <a href=\"" +
         Escape(e.trajectory) + "\">trajectory</a></figcaption></figure>\n";
  }
  h += "</div>\n";

  h += "<h2>Configuration (resolved)</h2>\n<pre>" + Escape(in.configuration) + "</pre>\n";
  h += "<p id=\"report-status\">images: not checked (the page's script did not run)</p>\n";
  h += kScript;
  h += "</body>\n</html>\n";
  return h;
}

std::string HtmlComparePage(const HtmlCompareInput& in) {
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>A against "
      "B</title>\n" +
      std::string(kStyle) + "</head>\n<body>\n<h1>A against B</h1>\n<ul>\n<li>A: <code>" +
      Escape(in.a) + "</code></li>\n<li>B: <code>" + Escape(in.b) + "</code></li>\n<li>" +
      std::to_string(in.files_compared) + " files compared, " + std::to_string(in.differences) +
      " differences beyond tolerance</li>\n</ul>\n";
  h += "<h2>What differs in the configuration</h2>\n";
  if (in.configuration.empty()) {
    h += "<p>Nothing: the same code and the same resolved configuration (run.yaml).</p>\n";
  } else {
    h += "<ul>\n";
    for (const auto& l : in.configuration) h += "<li>" + HtmlText(l) + "</li>\n";
    h += "</ul>\n";
  }
  h += "<h2>Paired differences B - A</h2>\n";
  if (in.paired.empty()) {
    h += "<p>No episode (map, path, agent, seed) is in both folders.</p>\n";
  } else {
    h += "<p>Per agent over the episodes both folders ran: the mean of B - A with its 95 % "
         "interval (resampling paths), and the two-sided p-value of Wilcoxon's signed-rank test "
         "on the per-path mean differences.</p>\n<table class=\"sortable\">\n<thead><tr>"
         "<th>agent</th><th>metric</th><th>episodes</th><th>paths</th><th>mean B - A</th>"
         "<th>95 % interval</th><th>p</th></tr></thead>\n<tbody>\n";
    for (const auto& p : in.paired)
      h += "<tr><td>" + Escape(p.agent) + "</td><td>" + Escape(p.metric) + "</td><td>" +
           std::to_string(p.episodes) + "</td><td>" + std::to_string(p.paths) + "</td>" +
           Cell(p.mean, 1, 4, "") + "<td>" +
           (std::isnan(p.low) ? "" : "[" + Number(p.low, 4) + ", " + Number(p.high, 4) + "]") +
           "</td>" + Cell(p.p, 1, 3, "") + "</tr>\n";
    h += "</tbody>\n</table>\n";
  }
  h += "<h2>Figures</h2>\n";
  if (in.figures.empty()) h += "<p>Neither folder has episodes to draw.</p>\n";
  for (const auto& f : in.figures) h += FigureHtml(f, f.file);
  h += "<h2>Every finding</h2>\n<pre>";
  for (const auto& l : in.lines) h += Escape(l) + "\n";
  h += "</pre>\n<p id=\"report-status\">images: not checked (the page's script did not "
       "run)</p>\n";
  h += kScript;
  h += "</body>\n</html>\n";
  return h;
}

}  // namespace imaginav::experiment
