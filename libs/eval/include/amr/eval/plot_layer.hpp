#pragma once
// The one plotting layer of reports: a figure is described as data (box, line or bar plot) and rendered
// (or bars grouped by dataset) to PNG by matplotlib (python3-matplotlib, Agg backend) through libs/eval/python/amr_plots.py.
#include <filesystem>
#include <string>
#include <vector>

namespace amr::eval {

struct Figure {
  enum class Kind { Box, Line, Bar, GroupedBar } kind = Kind::Box;
  std::string file;  ///< PNG file name (in the plot folder)
  std::string title, xlabel, ylabel;
  struct Series {
    std::string label;
    std::vector<double> x, y;  ///< Box: y = samples; Line: x, y; Bar: y[0]; GroupedBar: y per category (NaN: none)
  };
  std::vector<Series> series;
  std::vector<std::string> categories;  ///< GroupedBar: the x tick labels (e.g. datasets)
  bool logScale = false;
};

/// The plotting script: $AMR_PLOT_SCRIPT, else <exe dir>/../share/amr/amr_plots.py, else the source tree's.
std::filesystem::path plotScript();

/// Renders all figures into `dir`; returns the files written. Throws std::runtime_error when python3 or
/// matplotlib fails (the message says which).
std::vector<std::filesystem::path> renderFigures(const std::vector<Figure>& figures, const std::filesystem::path& dir);

/// Base64 of a file's bytes (for data: URIs in self-contained HTML).
std::string base64File(const std::filesystem::path& file);

}  // namespace amr::eval
