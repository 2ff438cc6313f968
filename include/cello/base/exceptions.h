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

  /**
   * Why @p text is not text a scene may hold (valid UTF-8 without
   * control characters, C0 or C1, a tab excepted): "byte 0xE9 at byte 4
   * is not UTF-8", "control character 0x1B at byte 0", or "" when it is.
   */
  std::string
  text_problem (const std::string &text);

  /**
   * @p text safe for a terminal: control characters (C0 and C1, but tabs
   * and, with @p keep_newlines, newlines) and bytes that are not UTF-8
   * written as \xHH, so that an echoed value cannot move the cursor,
   * change the terminal's colours or start a line of its own.
   */
  std::string
  printable (const std::string &text, bool keep_newlines = true);

  /**
   * A message for the terminal: its first part (the message) on one line,
   * printable (text, false); a usage text the command line appends after
   * "\nusage: " kept as it is.
   */
  std::string
  printable_message (const std::string &message);

  /// @p x with six significant digits, as messages quote a number.
  std::string
  short_number (double x);
} // namespace cello

#endif
