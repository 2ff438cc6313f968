// Exceptions that carry a message a user can act on. main() prints what()
// as one line and exits non-zero; nothing else in cello prints errors.
#ifndef CELLO_BASE_EXCEPTIONS_H
#define CELLO_BASE_EXCEPTIONS_H

#include <stdexcept>
#include <string>

namespace cello
{
  /**
   * @brief Bad input: a parameter file, an override, a mesh or a value.
   *
   * The message names where the problem is (file and line when there is
   * one, the entry) and what is allowed. Thrown before any output exists.
   */
  class InputError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /**
   * @brief A run that cannot go on (a constraint that does not converge, a
   * non-finite state). The message names the step and the object.
   */
  class RunError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /// "file:line: " or "file: " or "" — the prefix of a located message.
  std::string
  location_prefix (const std::string &file, unsigned int line = 0);

  /**
   * @p text as a message may quote it: whole when it is short, else its
   * first characters and its length ("12345678… (15000000 characters)"),
   * so that a pasted megabyte does not become the message.
   */
  std::string
  abbreviated (const std::string &text, std::size_t at_most = 80);

  /// @p x with six significant digits, as messages quote a number.
  std::string
  short_number (double x);
} // namespace cello

#endif
