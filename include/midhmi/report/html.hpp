#pragma once
// Text for HTML and SVG: escaping, and numbers written compactly. Every
// name that reaches the page (gesture names, file names, subject) comes
// from a file the user gave, so all of it goes through escape_html().
#include <string>
#include <string_view>

namespace midhmi::report {

/// `&`, `<`, `>`, `"` and `'` as entities: safe in element text and in
/// quoted attribute values alike.
std::string escape_html(std::string_view text);

/// A coordinate for an SVG attribute: one decimal (a tenth of a pixel is
/// below what a screen shows, and the page stays small), trailing zeros
/// dropped, "-0" written as "0". Non-finite values are written as "0": a
/// caller skips them before they get here; this only keeps the markup valid.
std::string coord(double v);

/// A value for people to read: `digits` significant digits, or "n/a" for
/// NaN and infinities.
std::string format_value(double v, int digits = 3);

/// A value with a fixed number of decimals ("n/a" when not finite).
std::string format_fixed(double v, int decimals);

}  // namespace midhmi::report
