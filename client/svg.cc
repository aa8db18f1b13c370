#include "client/svg.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace roboemu::client {
namespace {

std::string Num(double v) { return absl::StrFormat("%.6g", v); }

std::string Points(const std::vector<Vec2>& points) {
  std::string s;
  for (const Vec2& p : points) {
    if (!s.empty()) s += ' ';
    absl::StrAppend(&s, Num(p.x), ",", Num(-p.y));
  }
  return s;
}

}  // namespace

double EstimateTextWidth(absl::string_view text, double size) {
  // Characters, not bytes: UTF-8 continuation bytes do not count.
  int chars = 0;
  for (char c : text) chars += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return 0.6 * size * chars;
}

SvgWriter::SvgWriter(double min_x, double min_y, double max_x, double max_y,
                     double width_px)
    : min_x_(min_x),
      min_y_(min_y),
      max_x_(max_x),
      max_y_(max_y),
      width_px_(width_px) {}

std::string SvgWriter::Escape(absl::string_view text) {
  std::string out;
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
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string SvgWriter::Attributes(const SvgStyle& s) const {
  std::string a = absl::StrFormat(
      " stroke=\"%s\" stroke-width=\"%s\" fill=\"%s\"",
      Escape(s.stroke.empty() ? "none" : s.stroke), Num(s.stroke_width),
      Escape(s.fill.empty() ? "none" : s.fill));
  if (s.opacity != 1.0)
    absl::StrAppend(&a, " opacity=\"", Num(s.opacity), "\"");
  if (!s.dash.empty()) {
    absl::StrAppend(&a, " stroke-dasharray=\"", Escape(s.dash), "\"");
  }
  if (!s.css_class.empty()) {
    absl::StrAppend(&a, " class=\"", Escape(s.css_class), "\"");
  }
  return a;
}

void SvgWriter::Close(absl::string_view tag, absl::string_view title) {
  if (title.empty()) {
    body_ += "/>\n";
  } else {
    absl::StrAppend(&body_, "><title>", Escape(title), "</title></", tag,
                    ">\n");
  }
}

void SvgWriter::Line(Vec2 a, Vec2 b, const SvgStyle& style,
                     absl::string_view title) {
  absl::StrAppend(&body_, "<line x1=\"", Num(a.x), "\" y1=\"", Num(-a.y),
                  "\" x2=\"", Num(b.x), "\" y2=\"", Num(-b.y), "\"",
                  Attributes(style));
  Close("line", title);
}

void SvgWriter::Polygon(const std::vector<Vec2>& points, const SvgStyle& style,
                        absl::string_view title) {
  absl::StrAppend(&body_, "<polygon points=\"", Points(points), "\"",
                  Attributes(style));
  Close("polygon", title);
}

void SvgWriter::Polyline(const std::vector<Vec2>& points, const SvgStyle& style,
                         absl::string_view title) {
  absl::StrAppend(&body_, "<polyline points=\"", Points(points), "\"",
                  Attributes(style));
  Close("polyline", title);
}

void SvgWriter::AnimatedPolygon(const std::vector<std::vector<Vec2>>& frames,
                                double seconds_per_frame,
                                const SvgStyle& style) {
  std::string values;
  for (const std::vector<Vec2>& frame : frames) {
    absl::StrAppend(&values, values.empty() ? "" : ";", Points(frame));
  }
  absl::StrAppend(&body_, "<polygon points=\"", Points(frames.front()), "\"",
                  Attributes(style), "><animate attributeName=\"points\" ",
                  "values=\"", values, "\" dur=\"",
                  Num(seconds_per_frame * frames.size()),
                  "s\" repeatCount=\"indefinite\"/></polygon>\n");
}

void SvgWriter::Circle(Vec2 centre, double radius, const SvgStyle& style,
                       absl::string_view title) {
  absl::StrAppend(&body_, "<circle cx=\"", Num(centre.x), "\" cy=\"",
                  Num(-centre.y), "\" r=\"", Num(radius), "\"",
                  Attributes(style));
  Close("circle", title);
}

void SvgWriter::Text(Vec2 at, absl::string_view text, double size,
                     const SvgTextStyle& style) {
  absl::StrAppend(&body_, "<text x=\"", Num(at.x), "\" y=\"", Num(-at.y),
                  "\" font-size=\"", Num(size),
                  "\" font-family=\"sans-serif\" fill=\"", Escape(style.fill),
                  "\"");
  if (!style.anchor.empty()) {
    absl::StrAppend(&body_, " text-anchor=\"", Escape(style.anchor), "\"");
  }
  if (style.rotate_degrees != 0) {
    // SVG's y axis points down: a counter-clockwise turn is negative.
    absl::StrAppend(&body_, " transform=\"rotate(", Num(-style.rotate_degrees),
                    " ", Num(at.x), " ", Num(-at.y), ")\"");
  }
  if (!style.css_class.empty()) {
    absl::StrAppend(&body_, " class=\"", Escape(style.css_class), "\"");
  }
  absl::StrAppend(&body_, ">", Escape(text), "</text>\n");
}

void SvgWriter::ExtendRight(double max_x) {
  if (max_x <= max_x_) return;
  width_px_ *= (max_x - min_x_) / (max_x_ - min_x_);
  max_x_ = max_x;
}

void SvgWriter::BeginGroup(absl::string_view id, absl::string_view css_class) {
  absl::StrAppend(&body_, "<g id=\"", Escape(id), "\"");
  if (!css_class.empty()) {
    absl::StrAppend(&body_, " class=\"", Escape(css_class), "\"");
  }
  body_ += ">\n";
  ++open_groups_;
}

void SvgWriter::EndGroup() {
  if (open_groups_ == 0) return;
  body_ += "</g>\n";
  --open_groups_;
}

std::string SvgWriter::ToString() const {
  const double w = max_x_ - min_x_, h = max_y_ - min_y_;
  std::string out = absl::StrFormat(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%s\" height=\"%s\" "
      "viewBox=\"%s %s %s %s\">\n",
      Num(width_px_), Num(width_px_ * h / w), Num(min_x_), Num(-max_y_), Num(w),
      Num(h));
  out += body_;
  for (int i = 0; i < open_groups_; ++i) out += "</g>\n";
  out += "</svg>\n";
  return out;
}

}  // namespace roboemu::client
