// Helpers shared by the unit tests: files written into the test's
// temporary directory, and the message of the InputError a call throws.
#ifndef CELLO_TESTS_TEST_FILES_H
#define CELLO_TESTS_TEST_FILES_H

#include <cello/base/exceptions.h>

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <string>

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
} // namespace cello::testing_support

#endif
