#pragma once
// The one plotting layer of amr: every chart (reports' box, bar and line plots, the apps' time series and
// paths) is described as data and rendered to PNG by matplotlib (python3-matplotlib, Agg backend) through
// libs/core/python/amr_plots.py. Pictures drawn over a map image go through maps::MapCanvas instead.
#include <filesystem>
#include <string>
#include <vector>

namespace amr {

struct Figure {
  enum class Kind { Box, Line, Bar, GroupedBar } kind = Kind::Box;
  std::string file;  ///< PNG file name (in the output folder)
  std::string title, xlabel, ylabel;
  struct Series {
    std::string label;
    std::vector<double> x, y;  ///< Box: y = samples; Line: x, y; Bar: y[0]; GroupedBar: y per category (NaN: none)
    std::string color;         ///< matplotlib colour ("tab:green", "black"); empty: the next of the cycle
    std::string style;         ///< Line: matplotlib format, "-" (default), "--", ":", "o-" (with markers)
    double width = 1.5;        ///< Line width (points)
  };
  std::vector<Series> series;
  std::vector<std::string> categories;  ///< GroupedBar: the x tick labels (e.g. datasets)
  bool logScale = false;     ///< y axis
  bool logX = false;         ///< Line: x axis
  bool equalAspect = false;  ///< Line: one scale on both axes (paths in metres)
  /// When not empty the figure is these panels (each a Figure without `file`) in a grid of `columns`;
  /// `title` is then the figure's overall title.
  std::vector<Figure> panels;
  int columns = 1;
  double width = 0, height = 0;  ///< inches at 100 dpi; 0: chosen from the kind and the number of series
};

/// The plotting script: $AMR_PLOT_SCRIPT, else <exe dir>/../share/amr/amr_plots.py, else the source tree's.
std::filesystem::path plotScript();

struct RenderOptions {
  bool keepSpec = false;     ///< leave the figures' description in `dir`/figures.json (reports)
  bool pruneOthers = false;  ///< remove the other PNGs of `dir` (an earlier report's pictures)
};

/// Renders all figures into `dir` (atomically, each PNG); returns the files written. Throws std::runtime_error
/// when python3 or matplotlib fails (the message says which).
std::vector<std::filesystem::path> renderFigures(const std::vector<Figure>& figures, const std::filesystem::path& dir,
                                                 const RenderOptions& options = {});

/// Base64 of a file's bytes (for data: URIs in self-contained HTML).
std::string base64File(const std::filesystem::path& file);

}  // namespace amr
