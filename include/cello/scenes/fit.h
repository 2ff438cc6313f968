// Estimating one scene parameter from measured data (issue: parameter
// estimation): given points (load, observable), find the value of a
// parameter — by default the shape memory stiffness k_elas — that
// minimises the squared misfit of the simulated equilibrium curve, with
// Brent's bracketing minimiser in log(parameter).
#ifndef CELLO_SCENES_FIT_H
#define CELLO_SCENES_FIT_H

#include <cello/base/parameter_schema.h>

#include <ostream>
#include <string>
#include <vector>

namespace cello
{
  /// The Fit section, part of every scene.
  void
  declare_fit_parameters (SectionSpec &section);

  struct FitResult
  {
    std::string parameter;
    double      value        = 0;
    double      rms_residual = 0; ///< in the observable's unit
    /// of the value, from the residuals (linearised; n ≥ 2 points)
    double standard_error = 0;
    /// Why the data do not determine the value (a flat misfit, a 95 %
    /// interval wider than the bracket), or empty.
    std::string         not_determined;
    unsigned int        evaluations = 0; ///< simulated curves
    std::vector<double> loads, measured, simulated;
  };

  /// Reads "load, observable" pairs (a header line and '#' comments
  /// allowed); InputError with file and line on anything else.
  void
  read_fit_data (const std::string   &file,
                 std::vector<double> &loads,
                 std::vector<double> &observed);

  /**
   * Fits the Fit/Parameter of the scene @p prm_file (with @p overrides)
   * to @p data_file. Each candidate value runs the scene once per data
   * point, with Fit/Load entry set from Fit/Load template, and reads the
   * final value of Fit/Observable. Progress goes to @p log.
   */
  FitResult
  fit_scene_parameter (const std::string              &prm_file,
                       const std::vector<std::string> &overrides,
                       const std::string              &data_file,
                       std::ostream                   &log);
} // namespace cello

#endif
