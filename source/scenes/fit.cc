#include <cello/base/exceptions.h>
#include <cello/base/input_file.h>
#include <cello/scenes/fit.h>
#include <cello/scenes/scene.h>
#include <cello/scenes/simulator.h>

#include <boost/math/tools/minima.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace cello
{
  void
  declare_fit_parameters (SectionSpec &section)
  {
    section.declare ("Parameter",
                     "Shape memory/Stiffness",
                     Pattern::text (),
                     "",
                     "The entry that `cello fit` estimates.");
    section.declare ("Lower",
                     "0.1",
                     Pattern::real (0),
                     "",
                     "Lower end of the bracket searched (positive; the "
                     "search runs in log of the parameter).");
    section.declare ("Upper",
                     "1000",
                     Pattern::real (0),
                     "",
                     "Upper end of the bracket searched.");
    section.declare ("Load entry",
                     "Load/Force",
                     Pattern::text (),
                     "",
                     "The entry set from the first column of the data.");
    section.declare ("Load template",
                     "{}, 0, 0",
                     Pattern::text (),
                     "",
                     "How a load value becomes the Load entry's value: '{}' "
                     "stands for the number.");
    section.declare ("Observable",
                     "transverse_diameter",
                     Pattern::text (),
                     "",
                     "The final observable (summary.json) compared with the "
                     "second column of the data.");
    section.declare ("Relative tolerance",
                     "1e-3",
                     Pattern::real (1e-12, 0.5),
                     "",
                     "Relative accuracy of the fitted value.");
  }


  void
  read_fit_data (const std::string   &file,
                 std::vector<double> &loads,
                 std::vector<double> &observed)
  {
    check_input_file (file, "fit data", std::uintmax_t (64) << 20);
    std::ifstream in (file);
    std::string   line;
    unsigned int  number = 0;
    bool          first  = true; // the first line with text may be a header
    while (std::getline (in, line))
      {
        ++number;
        line = line.substr (0, line.find ('#'));
        if (line.find_first_not_of (" \t\r,") == std::string::npos)
          continue;
        std::replace (line.begin (), line.end (), ',', ' ');
        std::istringstream       words (line);
        std::vector<std::string> tokens;
        for (std::string token; words >> token;)
          tokens.push_back (token);
        // A token that strtod reads whole is a number (nan and inf too).
        const auto is_number = [] (const std::string &token, double &x) {
          char *end = nullptr;
          x         = std::strtod (token.c_str (), &end);
          return !token.empty () && *end == '\0';
        };
        double     a = 0, b = 0;
        const bool numbers = tokens.size () == 2 && is_number (tokens[0], a) &&
                             is_number (tokens[1], b);
        const bool header =
          first && !tokens.empty () && !is_number (tokens[0], a);
        first = false;
        if (header)
          continue;
        if (!numbers)
          throw InputError (location_prefix (file, number) +
                            "expected two numbers 'load, observable'");
        if (!std::isfinite (a) || !std::isfinite (b))
          throw InputError (location_prefix (file, number) + "'" +
                            (std::isfinite (a) ? tokens[1] : tokens[0]) +
                            "' is not a finite number");
        loads.push_back (a);
        observed.push_back (b);
      }
    if (loads.size () < 2)
      throw InputError (file + ": needs at least two data points");
  }


  namespace
  {
    std::string
    substitute (std::string text, const double value)
    {
      std::ostringstream number;
      number.precision (17);
      number << value;
      const auto at = text.find ("{}");
      if (at == std::string::npos)
        throw InputError ("Fit/Load template '" + text +
                          "' has no '{}' for the load value");
      return text.replace (at, 2, number.str ());
    }

    double
    simulate (const std::string       &prm_file,
              std::vector<std::string> overrides,
              const std::string       &observable)
    {
      std::vector<std::string> notes;
      Scene                    scene = Scene::load (prm_file, overrides, notes);
      RunOptions               options;
      options.write_files = false;
      Simulator simulator (scene, options);
      simulator.run ();
      for (const auto &[name, value] : simulator.observe ())
        if (name == observable)
          return value;
      std::string known;
      for (const auto &item : simulator.observe ())
        known += (known.empty () ? "'" : ", '") + item.first + "'";
      throw InputError ("Fit/Observable '" + observable +
                        "' is not an observable of this scene; it has " +
                        known);
    }
  } // namespace


  FitResult
  fit_scene_parameter (const std::string              &prm_file,
                       const std::vector<std::string> &overrides,
                       const std::string              &data_file,
                       std::ostream                   &log)
  {
    std::vector<std::string> notes;
    const Scene              base = Scene::load (prm_file, overrides, notes);
    const auto               fit  = base.values.section ("Fit");
    FitResult                result;
    result.parameter = fit.get ("Parameter");
    read_fit_data (data_file, result.loads, result.measured);
    const double lower = fit.get_double ("Lower"),
                 upper = fit.get_double ("Upper");
    if (!(lower > 0))
      fit.fail ("Lower",
                "must be positive (the search runs in the log of "
                "the parameter)");
    if (!(upper > lower))
      fit.fail ("Upper", "must be above Fit/Lower = " + short_number (lower));
    const std::string load_entry = fit.get ("Load entry");
    const std::string templ      = fit.get ("Load template");
    const std::string observable = fit.get ("Observable");

    // A candidate the scene refuses (a stiffness past the stability limit
    // of its time step, say) is the bracket's doing: the message names
    // the end it came from.
    const auto curve = [&] (const double value) {
      std::vector<double> out;
      for (const double load : result.loads)
        {
          auto o = overrides;
          o.push_back (result.parameter + "=" + substitute ("{}", value));
          o.push_back (load_entry + "=" + substitute (templ, load));
          try
            {
              out.push_back (simulate (prm_file, o, observable));
            }
          catch (const InputError &e)
            {
              const bool        high = value > std::sqrt (lower * upper);
              const std::string end  = high ? "Upper" : "Lower";
              fit.fail (end,
                        "the bracket reaches " + result.parameter + " = " +
                          short_number (value) +
                          ", where the scene is "
                          "refused (" +
                          e.what () + "); " + (high ? "lower" : "raise") +
                          " Fit/" + end);
            }
        }
      ++result.evaluations;
      return out;
    };
    double     least = INFINITY, most = 0; // the misfits seen
    const auto misfit = [&] (const double log_value) {
      const auto simulated = curve (std::exp (log_value));
      double     sum       = 0;
      for (std::size_t i = 0; i < simulated.size (); ++i)
        sum += std::pow (simulated[i] - result.measured[i], 2);
      least = std::min (least, sum);
      most  = std::max (most, sum);
      log << "cello fit: " << result.parameter << " = " << std::exp (log_value)
          << ": rms misfit " << std::sqrt (sum / simulated.size ()) << "\n";
      return sum;
    };
    const int bits = static_cast<int> (std::ceil (
                       -std::log2 (fit.get_double ("Relative tolerance")))) +
                     1;
    const auto best  = boost::math::tools::brent_find_minima (misfit,
                                                             std::log (lower),
                                                             std::log (upper),
                                                             bits);
    result.value     = std::exp (best.first);
    result.simulated = curve (result.value);
    double sum       = 0;
    for (std::size_t i = 0; i < result.simulated.size (); ++i)
      sum += std::pow (result.simulated[i] - result.measured[i], 2);
    result.rms_residual = std::sqrt (sum / result.simulated.size ());
    // The standard error of the value from the residuals, linearised at
    // the best value: σ² = s² / Σ J_i², s² = Σ r_i² / (n − 1), J_i the
    // derivative of point i by the parameter (central differences, two
    // more curves). It says how well the data fix the value, given the
    // model; not how right the model is.
    const std::size_t n = result.simulated.size ();
    if (n > 1)
      {
        const double h  = 1e-3 * result.value;
        const auto   up = curve (result.value + h),
                   down = curve (result.value - h);
        double jj       = 0;
        for (std::size_t i = 0; i < n; ++i)
          jj += std::pow ((up[i] - down[i]) / (2 * h), 2);
        result.standard_error =
          jj > 0 ? std::sqrt (sum / double (n - 1) / jj) : INFINITY;
      }
    // Whether the data determine the value: a misfit that does not change
    // over the bracket (the observable does not see the parameter), or a
    // 95 % interval wider than the bracket, do not.
    const double interval = 1.96 * result.standard_error;
    if (!(most > least * (1 + 1e-9) + 1e-300))
      result.not_determined =
        "the misfit is the same (" + short_number (least) + ") wherever " +
        result.parameter + " lies in [" + short_number (lower) + ", " +
        short_number (upper) + "]: " + observable + " does not depend on it";
    else if (!(2 * interval < upper - lower))
      result.not_determined =
        "its 95 % interval " + short_number (result.value) + " ± " +
        short_number (interval) + " is wider than the bracket [" +
        short_number (lower) + ", " + short_number (upper) + "]";
    // Within 1 % of an end, the minimum may lie outside the bracket.
    if (std::abs (best.first - std::log (lower)) < std::log (1.01) ||
        std::abs (best.first - std::log (upper)) < std::log (1.01))
      log << "cello fit: warning: the best value " << result.value
          << " lies within 1 % of an end of the bracket [" << lower << ", "
          << upper << "] (Fit/Lower, Fit/Upper); the minimum may lie "
          << "outside it: widen it\n";
    return result;
  }
} // namespace cello
