#pragma once
// A step timeline: one row per source (the true labels, the decoded
// gesture), each a sequence of coloured bands over time, one colour per
// class, with a time axis and a legend of the classes.
#include <string>
#include <vector>

#include "midhmi/report/scale.hpp"

namespace midhmi::report {

struct Band {
  double t0 = 0, t1 = 0;
  int category = -1;  ///< index into the categories; -1: nothing there (drawn as a gap)
};

struct TimelineRow {
  std::string name;
  std::vector<Band> bands;
};

/// Bands from a value held from each time to the next (a decoder's output
/// per window): consecutive equal values merge into one band, the last
/// value lasts until `t_end`. Times must increase.
std::vector<Band> bands_from_steps(const std::vector<double>& t, const std::vector<int>& values, double t_end);

struct TimelineOptions {
  double width = 900;
  double row_height = 22;
  std::string x_label = "time (s)";
  /// One colour per category; empty: class_colour() of each index.
  std::vector<std::string> colours;
};

/// The <svg id=...>. Bands shorter than a tenth of a pixel are not drawn
/// (they would not show, and a flickering decoder makes thousands).
/// `categories` name the classes in the legend; `domain` is the time axis.
std::string timeline(const std::string& id, const std::string& title, const std::vector<TimelineRow>& rows,
                     const std::vector<std::string>& categories, Interval domain, const TimelineOptions& options);

}  // namespace midhmi::report
