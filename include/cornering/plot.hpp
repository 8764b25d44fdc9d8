// Handling diagrams as pictures: a curves CSV (`cornering sweep`, `cornering
// paper`) drawn by gnuplot, run as a separate process.
#pragma once

#include <stdexcept>
#include <string>

namespace cornering {

/// A picture that could not be drawn; kind() says whose fault it is.
class PlotError : public std::runtime_error {
 public:
  enum class Kind {
    bad_input,       ///< the CSV lacks a needed column or holds no curve
    gnuplot_missing, ///< gnuplot is not installed (Debian: apt-get install gnuplot-nox)
    gnuplot_failed,  ///< gnuplot ran and failed
    io,              ///< the picture could not be written
  };
  PlotError(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

/// What to draw and how big.
struct PlotOptions {
  /// The ordinate: delta_minus_l_rho (the handling diagram, default), Mz2, xi,
  /// understeer_gradient, beta, or any numeric column of the CSV. Angles are
  /// drawn in degrees, ay in m/s^2.
  std::string y = "delta_minus_l_rho";
  std::string title;   ///< empty: a title from the manoeuvres
  int width = 960;     ///< pixels (PNG) or points (SVG)
  int height = 640;
};

/// Checks before any work that `output` can take a picture: a .png or .svg
/// name in a writable folder. Throws PlotError.
void check_plot_output(const std::string& output);

/// Draws every curve of `csv_text` (one line per curve id, folds marked) into
/// `output`, a .png or .svg file, written whole or not at all. Throws PlotError.
void plot_curves(const std::string& csv_text, const std::string& output, const PlotOptions& options = {});

}  // namespace cornering
