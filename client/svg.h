// A small SVG writer in world coordinates (y up), used for scenes and, later,
// error-curve plots.
#ifndef ROBOEMU_CLIENT_SVG_H_
#define ROBOEMU_CLIENT_SVG_H_

#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "core/base/geometry.h"

namespace roboemu::client {

// Drawing attributes; empty strings are omitted.
struct SvgStyle {
  std::string stroke = "black";
  double stroke_width = 0.02;  // world units
  std::string fill = "none";
  double opacity = 1.0;
  std::string dash;  // stroke-dasharray, world units
  std::string css_class;
};

// Text attributes; empty strings are omitted.
struct SvgTextStyle {
  std::string fill = "black";
  std::string anchor;         // text-anchor: "middle" or "end"; "": start
  double rotate_degrees = 0;  // counter-clockwise about the anchor point
  std::string css_class;
};

// An estimate of the rendered width of `text` in a sans-serif font of
// `size` (0.6 em per character, a little above the average of Latin
// letters and digits), in the units of `size`. Layouts use it to make room.
double EstimateTextWidth(absl::string_view text, double size);

// Collects SVG elements and writes a standalone document. World coordinates
// with y up are mapped to SVG's y-down user space by negating y, so the
// viewBox is (min_x, -max_y, width, height). Not thread-safe.
class SvgWriter {
 public:
  // The visible world rectangle and the document's width in pixels (the
  // height follows the aspect ratio).
  SvgWriter(double min_x, double min_y, double max_x, double max_y,
            double width_px = 800);

  // Each element takes an optional tooltip `title` (an SVG <title> child).
  void Line(Vec2 a, Vec2 b, const SvgStyle& style,
            absl::string_view title = "");
  void Polygon(const std::vector<Vec2>& points, const SvgStyle& style,
               absl::string_view title = "");
  void Polyline(const std::vector<Vec2>& points, const SvgStyle& style,
                absl::string_view title = "");
  void Circle(Vec2 centre, double radius, const SvgStyle& style,
              absl::string_view title = "");
  // A polygon animated (SVG's SMIL <animate> of its points) through
  // `frames`, `seconds_per_frame` each, repeating; drawn as frames[0] where
  // animation is off. `frames` must not be empty.
  void AnimatedPolygon(const std::vector<std::vector<Vec2>>& frames,
                       double seconds_per_frame, const SvgStyle& style);
  // Text whose baseline is anchored at `at` (its left end unless
  // style.anchor says otherwise), `size` in world units.
  void Text(Vec2 at, absl::string_view text, double size,
            const SvgTextStyle& style = {});
  // Groups following elements (<g id=... class=...>) until EndGroup().
  void BeginGroup(absl::string_view id, absl::string_view css_class = "");
  void EndGroup();

  // Widens the visible rectangle to `max_x` (if larger), keeping the scale:
  // the document grows by as many pixels.
  void ExtendRight(double max_x);

  double min_x() const { return min_x_; }
  double min_y() const { return min_y_; }
  double max_x() const { return max_x_; }
  double max_y() const { return max_y_; }

  // Returns the complete document.
  std::string ToString() const;

  // Returns `text` with &, <, >, " and ' escaped.
  static std::string Escape(absl::string_view text);

 private:
  std::string Attributes(const SvgStyle& style) const;
  void Close(absl::string_view tag, absl::string_view title);

  double min_x_, min_y_, max_x_, max_y_, width_px_;
  std::string body_;
  int open_groups_ = 0;
};

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_SVG_H_
