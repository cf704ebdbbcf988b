#pragma once
// Fitting a line of text into a width without a font engine: an SVG is drawn by whatever
// font the viewer has (DejaVu Sans where Helvetica and Arial are missing, as on the lab's
// Debian machines), so the width is estimated conservatively from the widest of those
// fonts per class of character, and a title too wide for its figure is shrunk, then wrapped.
#include <string>
#include <string_view>
#include <vector>

namespace rig::report {

// Estimated width in px of `text` at font size `font_px`, never less than DejaVu Sans or
// Helvetica would draw it (per character class: narrow i l . , space; digits; lower case;
// upper case; wide m w M W @ %; any other code point as wide). Bold is 15 % wider.
double text_width_px(std::string_view text, double font_px, bool bold = false);

struct FittedText {
  double font_px = 0;
  std::vector<std::string> lines;  // at least one
};

// The text at font_px if it fits max_width_px; else at a smaller size down to min_font_px;
// else wrapped at words at min_font_px (a word wider than the width alone is broken).
// Every line's text_width_px at the returned size is <= max_width_px.
FittedText fit_text(const std::string& text, double max_width_px, double font_px, double min_font_px,
                    bool bold = false);

}  // namespace rig::report
