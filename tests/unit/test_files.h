// Helpers shared by the unit tests: files written into the test's
// temporary directory.
#ifndef CELLO_TESTS_TEST_FILES_H
#define CELLO_TESTS_TEST_FILES_H

#include <gtest/gtest.h>

#include <fstream>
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
} // namespace cello::testing_support

#endif
