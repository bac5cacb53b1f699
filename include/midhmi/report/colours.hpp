#pragma once
// The page's colours: one per gesture class, and a sequential map for
// heat maps.
#include <string>

namespace midhmi::report {

/// The colour of class `index` ("#rrggbb"). Class 0 (rest, by the
/// project's convention) is a light grey, so that the grasps stand out
/// against it; the others cycle through ten distinct hues.
std::string class_colour(int index);

/// The colour of the series `index` of a line plot (truth, estimate, ...).
std::string series_colour(int index);

/// A sequential map from dark blue (0) through green to yellow (1), after
/// matplotlib's viridis: ordered in lightness, and readable by people who
/// do not see red and green apart. Values outside [0, 1] are clamped; NaN
/// is a neutral grey.
std::string sequential_colour(double fraction);

}  // namespace midhmi::report
