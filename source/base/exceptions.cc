#include <cello/base/exceptions.h>

#include <sstream>

namespace cello
{
  std::string
  location_prefix (const std::string &file, const unsigned int line)
  {
    if (file.empty ())
      return "";
    if (line == 0)
      return file + ": ";
    return file + ":" + std::to_string (line) + ": ";
  }


  std::string
  short_number (const double x)
  {
    std::ostringstream text;
    text.precision (6);
    text << x;
    return text.str ();
  }


  std::string
  abbreviated (const std::string &text, const std::size_t at_most)
  {
    if (text.size () <= at_most)
      return text;
    // Cut at a character boundary of UTF-8, not inside one.
    std::size_t cut = at_most * 3 / 4;
    while (cut > 0 && (static_cast<unsigned char> (text[cut]) & 0xC0) == 0x80)
      --cut;
    return text.substr (0, cut) + "… (" + std::to_string (text.size ()) +
           " characters)";
  }
} // namespace cello
