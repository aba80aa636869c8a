// SPDX-License-Identifier: MIT
#include "gics/app/plot_export.h"

#include "gics/render/plot_axes.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace gics::app {
namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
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
      default:
        out += c;
    }
  }
  return out;
}

std::string rgb(const render::Rgba& c) {
  std::ostringstream s;
  s << "rgb(" << std::lround(255 * c[0]) << "," << std::lround(255 * c[1]) << ","
    << std::lround(255 * c[2]) << ")";
  return s.str();
}

}  // namespace

std::string plot_csv(const std::vector<render::PlotSeries>& series) {
  std::ostringstream s;
  s.precision(17);
  s << "series,index,radius,length,event\n";
  for (const render::PlotSeries& p : series)
    for (std::size_t i = 0; i < p.x.size(); ++i)
      s << csv_field(p.name) << "," << i << "," << p.x[i] << "," << p.y[i] << ","
        << (std::find(p.events.begin(), p.events.end(), i) != p.events.end() ? 1 : 0) << "\n";
  return s.str();
}

std::string plot_svg(const std::vector<render::PlotSeries>& series, const PlotSvgOptions& o) {
  constexpr double kPointsPerMm = 72.0 / 25.4;
  const double width = o.millimetres ? o.width * kPointsPerMm : o.width;
  const double height = o.millimetres ? o.height * kPointsPerMm : o.height;
  const double font = o.millimetres ? 8.0 : 12.0;
  const render::PlotAxes axes = render::plot_axes(series, o.marks);
  // The legend's rows above the axes: one per series, one for the marks.
  std::size_t legend_rows = o.marks.empty() ? 0 : 1;
  for (const auto& p : series) legend_rows += p.name.empty() ? 0 : 1;
  const double top = (o.title.empty() ? 0.5 : 1.6) * font +
                     1.3 * font * static_cast<double>(legend_rows) + 0.5 * font;
  const double left = 5.5 * font, right = 1.5 * font, bottom = 3.2 * font;
  const double w = std::max(1.0, width - left - right), h = std::max(1.0, height - top - bottom);
  const auto X = [&](double x) { return left + (x - axes.x0) / (axes.x1 - axes.x0) * w; };
  const auto Y = [&](double y) { return top + h - (y - axes.y0) / (axes.y1 - axes.y0) * h; };
  std::ostringstream s;
  s.precision(6);
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
       "width=\""
    << o.width << (o.millimetres ? "mm" : "") << "\" height=\"" << o.height
    << (o.millimetres ? "mm" : "") << "\" viewBox=\"0 0 " << width << " " << height
    << "\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"" << font << "\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!o.title.empty())
    s << "<text x=\"" << 0.5 * font << "\" y=\"" << 1.2 * font << "\">" << xml_escape(o.title)
      << "</text>\n";
  for (const double t : axes.x_ticks)
    s << "<line x1=\"" << X(t) << "\" y1=\"" << top << "\" x2=\"" << X(t) << "\" y2=\"" << top + h
      << "\" stroke=\"#e1e1e1\" stroke-width=\"0.5\"/><line x1=\"" << X(t) << "\" y1=\"" << top + h
      << "\" x2=\"" << X(t) << "\" y2=\"" << top + h + 0.3 * font
      << "\" stroke=\"black\" stroke-width=\"0.6\"/><text x=\"" << X(t) << "\" y=\""
      << top + h + 1.4 * font << "\" text-anchor=\"middle\">" << render::format_tick(t)
      << "</text>\n";
  for (const double t : axes.y_ticks)
    s << "<line x1=\"" << left << "\" y1=\"" << Y(t) << "\" x2=\"" << left + w << "\" y2=\"" << Y(t)
      << "\" stroke=\"#e1e1e1\" stroke-width=\"0.5\"/><line x1=\"" << left - 0.3 * font
      << "\" y1=\"" << Y(t) << "\" x2=\"" << left << "\" y2=\"" << Y(t)
      << "\" stroke=\"black\" stroke-width=\"0.6\"/><text x=\"" << left - 0.5 * font << "\" y=\""
      << Y(t) + 0.35 * font << "\" text-anchor=\"end\">" << render::format_tick(t) << "</text>\n";
  s << "<path d=\"M" << left << "," << top << " V" << top + h << " H" << left + w
    << "\" fill=\"none\" stroke=\"black\" stroke-width=\"0.8\"/>\n"
    << "<text x=\"" << left + w / 2 << "\" y=\"" << height - 0.5 * font
    << "\" text-anchor=\"middle\">" << xml_escape(o.x_label) << "</text>\n"
    << "<text transform=\"translate(" << 1.1 * font << "," << top + h / 2
    << ") rotate(-90)\" text-anchor=\"middle\">" << xml_escape(o.y_label) << "</text>\n";
  for (const render::PlotMark& m : o.marks)
    if (std::isfinite(m.x))
      s << "<line x1=\"" << X(m.x) << "\" y1=\"" << top + h << "\" x2=\"" << X(m.x) << "\" y2=\""
        << top + h - 0.7 * font << "\" stroke=\"" << rgb(m.color) << "\" stroke-width=\"1.2\"/>\n";
  double legend_y = (o.title.empty() ? 0.5 : 1.6) * font + 1.0 * font;
  for (const auto& p : series) {
    s << "<polyline fill=\"none\" stroke-width=\"1.2\" stroke-linejoin=\"round\" stroke=\""
      << rgb(p.color) << "\" points=\"";
    bool first = true;
    for (std::size_t i = 0; i < p.x.size() && i < p.y.size(); ++i) {
      if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i])) continue;
      s << (first ? "" : " ") << X(p.x[i]) << "," << Y(p.y[i]);
      first = false;
    }
    s << "\"><title>" << xml_escape(p.name) << "</title></polyline>\n";
    for (const std::size_t i : p.events)
      if (i < p.x.size() && i < p.y.size())
        s << "<circle cx=\"" << X(p.x[i]) << "\" cy=\"" << Y(p.y[i]) << "\" r=\"" << 0.25 * font
          << "\" fill=\"none\" stroke=\"" << rgb(p.color) << "\" stroke-width=\"0.8\"/>\n";
    if (p.name.empty()) continue;
    s << "<line x1=\"" << left << "\" y1=\"" << legend_y - 0.35 * font << "\" x2=\""
      << left + 1.5 * font << "\" y2=\"" << legend_y - 0.35 * font << "\" stroke=\"" << rgb(p.color)
      << "\" stroke-width=\"1.5\"/><text x=\"" << left + 2.0 * font << "\" y=\"" << legend_y
      << "\">" << xml_escape(p.name) << "</text>\n";
    legend_y += 1.3 * font;
  }
  if (!o.marks.empty()) {
    for (int k = 0; k < 4; ++k) {
      const std::size_t i =
          o.marks.size() == 1 ? 0 : static_cast<std::size_t>(k) * (o.marks.size() - 1) / 3;
      const double x = left + (0.2 + 0.35 * k) * font;
      s << "<line x1=\"" << x << "\" y1=\"" << legend_y - 0.75 * font << "\" x2=\"" << x
        << "\" y2=\"" << legend_y + 0.05 * font << "\" stroke=\"" << rgb(o.marks[i].color)
        << "\" stroke-width=\"1.2\"/>\n";
    }
    s << "<text x=\"" << left + 2.0 * font << "\" y=\"" << legend_y << "\">"
      << xml_escape(o.marks_label) << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace gics::app
