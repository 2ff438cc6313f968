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

    // A C1 control character (U+0080 to U+009F: 0xC2 0x80-0x9F), which
    // terminals may obey as they do ESC sequences (U+009B is CSI).
    bool
    c1_control (const std::string &text, const std::size_t at)
    {
      return at + 1 < text.size () &&
             static_cast<unsigned char> (text[at]) == 0xC2 &&
             static_cast<unsigned char> (text[at + 1]) >= 0x80 &&
             static_cast<unsigned char> (text[at + 1]) <= 0x9F;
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
        if (c1_control (text, k))
          return "control character U+00" +
                 hex_byte (static_cast<unsigned char> (text[k + 1]))
                   .substr (2) +
                 " at byte " + std::to_string (k);
        k += n;
      }
    return "";
  }


  std::string
  printable (const std::string &text, const bool keep_newlines)
  {
    std::string out;
    for (std::size_t k = 0; k < text.size ();)
      {
        const auto        b = static_cast<unsigned char> (text[k]);
        const std::size_t n = utf8_length (text, k);
        if (c1_control (text, k))
          {
            char escaped[16];
            std::snprintf (escaped,
                           sizeof (escaped),
                           "\\xC2\\x%02X",
                           static_cast<unsigned char> (text[k + 1]));
            out += escaped;
            k += 2;
            continue;
          }
        if (n == 0 ||
            (b < 0x20 && b != '\t' && (b != '\n' || !keep_newlines)) ||
            b == 0x7F)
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
  printable_message (const std::string &message)
  {
    const auto usage = message.find ("\nusage: ");
    if (usage == std::string::npos)
      return printable (message, false);
    return printable (message.substr (0, usage), false) + "\n" +
           printable (message.substr (usage + 1));
  }


  std::string
  abbreviated (const std::string &text, const std::size_t at_most)
  {
    if (text.size () <= at_most)
      return printable (text, false);
    // Cut at a character boundary of UTF-8, not inside one.
    std::size_t cut = at_most * 3 / 4;
    while (cut > 0 && (static_cast<unsigned char> (text[cut]) & 0xC0) == 0x80)
      --cut;
    return printable (text.substr (0, cut), false) + "… (" +
           std::to_string (text.size ()) + " characters)";
  }
} // namespace cello
