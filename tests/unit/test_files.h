// Helpers shared by the unit tests: files written into the test's
// temporary directory, the message of the InputError a call throws, and
// an effect built from its declared defaults and a few entries.
#ifndef CELLO_TESTS_TEST_FILES_H
#define CELLO_TESTS_TEST_FILES_H

#include <cello/base/exceptions.h>
#include <cello/effects/interface.h>

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace cello::testing_support
{
  /// Writes @p text to <temporary directory>/@p name; returns the path.
  inline std::string
  write_temporary (const std::string &name, const std::string &text)
  {
    const std::string path = testing::TempDir () + name;
    std::ofstream (path) << text;
    return path;
  }

  /// The message of the InputError @p f throws, or "(no error)".
  inline std::string
  input_error_of (const std::function<void ()> &f)
  {
    try
      {
        f ();
      }
    catch (const InputError &e)
      {
        return e.what ();
      }
    return "(no error)";
  }

  /// The effect @p name with its defaults and @p entries set.
  inline std::unique_ptr<Effect>
  make_effect (const std::string                                      &name,
               const std::vector<std::pair<std::string, std::string>> &entries)
  {
    ParameterValues values;
    SectionSpec     spec;
    const auto     &plugin = EffectRegistry::instance ().get (name, "");
    plugin.declare_parameters (spec);
    for (const auto &e : spec.entries ())
      values.set (e.name, e.default_value, {});
    for (const auto &[entry, value] : entries)
      values.set (entry, value, {});
    auto effect  = plugin.create (values);
    effect->name = name;
    return effect;
  }
} // namespace cello::testing_support

#endif
