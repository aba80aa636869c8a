// SPDX-License-Identifier: MIT
#include "plot_export.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace gics::viewer {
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

std::vector<double> nice_ticks(double lo, double hi, int count) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  const double raw = (hi - lo) / std::max(1, count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step)
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return ticks;
}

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

std::string plot_svg(const std::vector<render::PlotSeries>& series, const std::string& x_label,
                     const std::string& y_label, int width, int height) {
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;
  for (const auto& p : series) {
    for (const float x : p.x) x1 = std::max(x1, static_cast<double>(x));
    for (const float y : p.y) y1 = std::max(y1, static_cast<double>(y));
  }
  if (x1 <= x0) x1 = 1.0;
  if (y1 <= y0) y1 = 1.0;
  const double left = 64, right = 16, top = 16, bottom = 48;
  const double w = width - left - right, h = height - top - bottom;
  const auto X = [&](double x) { return left + (x - x0) / (x1 - x0) * w; };
  const auto Y = [&](double y) { return top + h - (y - y0) / (y1 - y0) * h; };
  std::ostringstream s;
  s.precision(6);
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << w << "\" height=\"" << h
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  for (const double t : nice_ticks(x0, x1))
    s << "<line x1=\"" << X(t) << "\" y1=\"" << top + h << "\" x2=\"" << X(t) << "\" y2=\""
      << top + h + 4 << "\" stroke=\"black\"/><text x=\"" << X(t) << "\" y=\"" << top + h + 17
      << "\" text-anchor=\"middle\">" << t << "</text>\n";
  for (const double t : nice_ticks(y0, y1))
    s << "<line x1=\"" << left - 4 << "\" y1=\"" << Y(t) << "\" x2=\"" << left << "\" y2=\"" << Y(t)
      << "\" stroke=\"black\"/><text x=\"" << left - 7 << "\" y=\"" << Y(t) + 4
      << "\" text-anchor=\"end\">" << t << "</text>\n";
  s << "<text x=\"" << left + w / 2 << "\" y=\"" << height - 10 << "\" text-anchor=\"middle\">"
    << xml_escape(x_label) << "</text>\n"
    << "<text transform=\"translate(14," << top + h / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << xml_escape(y_label) << "</text>\n";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& p = series[k];
    s << "<polyline fill=\"none\" stroke-width=\"1.5\" stroke=\"" << rgb(p.color) << "\" points=\"";
    for (std::size_t i = 0; i < p.x.size(); ++i)
      s << (i ? " " : "") << X(p.x[i]) << "," << Y(p.y[i]);
    s << "\"><title>" << xml_escape(p.name) << "</title></polyline>\n";
    for (const std::size_t i : p.events)
      if (i < p.x.size())
        s << "<circle cx=\"" << X(p.x[i]) << "\" cy=\"" << Y(p.y[i])
          << "\" r=\"3\" fill=\"none\" stroke=\"" << rgb(p.color) << "\"/>\n";
    const double ly = top + 14 + 16 * static_cast<double>(k);
    s << "<line x1=\"" << left + w - 150 << "\" y1=\"" << ly - 4 << "\" x2=\"" << left + w - 130
      << "\" y2=\"" << ly - 4 << "\" stroke=\"" << rgb(p.color)
      << "\" stroke-width=\"2\"/><text x=\"" << left + w - 125 << "\" y=\"" << ly << "\">"
      << xml_escape(p.name) << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace gics::viewer
