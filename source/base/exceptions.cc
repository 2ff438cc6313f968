#include <cello/base/exceptions.h>

#include <cstdio>
#include <sstream>

namespace cello
{
  namespace
  {
    // The length of the valid UTF-8 sequence at @p at, or 0.
    std::size_t
    utf8_length (const std::string &text, const std::size_t at)
    {
      const auto byte = [&] (const std::size_t k) {
        return k < text.size () ? static_cast<unsigned char> (text[k]) : 0u;
      };
      const unsigned int b         = byte (at);
      const auto         continues = [&] (const std::size_t k) {
        return (byte (k) & 0xC0) == 0x80;
      };
      if (b < 0x80)
        return 1;
      if (b >= 0xC2 && b <= 0xDF)
        return continues (at + 1) ? 2 : 0;
      if (b >= 0xE0 && b <= 0xEF)
        {
          const unsigned int c = byte (at + 1);
          // No overlong forms (E0 below A0) and no surrogates (ED above 9F).
          if ((b == 0xE0 && c < 0xA0) || (b == 0xED && c > 0x9F))
            return 0;
          return continues (at + 1) && continues (at + 2) ? 3 : 0;
        }
      if (b >= 0xF0 && b <= 0xF4)
        {
          const unsigned int c = byte (at + 1);
          if ((b == 0xF0 && c < 0x90) || (b == 0xF4 && c > 0x8F))
            return 0;
          return continues (at + 1) && continues (at + 2) && continues (at + 3)
                   ? 4
                   : 0;
        }
      return 0;
    }

    std::string
    hex_byte (const unsigned char b)
    {
      char text[8];
      std::snprintf (text, sizeof (text), "0x%02X", b);
      return text;
    }
  } // namespace


  std::string
  text_problem (const std::string &text)
  {
    for (std::size_t k = 0; k < text.size ();)
      {
        const auto        b = static_cast<unsigned char> (text[k]);
        const std::size_t n = utf8_length (text, k);
        if (n == 0)
          return "byte " + hex_byte (b) + " at byte " + std::to_string (k) +
                 " is not UTF-8";
        if ((b < 0x20 && b != '\t') || b == 0x7F)
          return "control character " + hex_byte (b) + " at byte " +
                 std::to_string (k);
        k += n;
      }
    return "";
  }


  std::string
  printable (const std::string &text)
  {
    std::string out;
    for (std::size_t k = 0; k < text.size ();)
      {
        const auto        b = static_cast<unsigned char> (text[k]);
        const std::size_t n = utf8_length (text, k);
        if (n == 0 || (b < 0x20 && b != '\n' && b != '\t') || b == 0x7F)
          {
            char escaped[8];
            std::snprintf (escaped, sizeof (escaped), "\\x%02X", b);
            out += escaped;
            ++k;
            continue;
          }
        out.append (text, k, n);
        k += n;
      }
    return out;
  }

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
      return printable (text);
    // Cut at a character boundary of UTF-8, not inside one.
    std::size_t cut = at_most * 3 / 4;
    while (cut > 0 && (static_cast<unsigned char> (text[cut]) & 0xC0) == 0x80)
      --cut;
    return printable (text.substr (0, cut)) + "… (" +
           std::to_string (text.size ()) + " characters)";
  }
} // namespace cello
