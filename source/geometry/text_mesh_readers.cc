#include "text_mesh_readers.h"

#include <cello/base/exceptions.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace cello
{
  namespace
  {
    // Far beyond any cell surface; keeps a count in a broken header from
    // reserving the machine's memory.
    constexpr long long max_items = 10000000;

    class Lines
    {
    public:
      explicit Lines (const std::string &filename)
        : filename (filename)
        , in (filename, std::ios::binary)
      {}

      // The next line that is not blank once '#' comments are cut.
      bool
      next (std::istringstream &words)
      {
        std::string line;
        while (std::getline (in, line))
          {
            ++number;
            if (line.find ('\0') != std::string::npos)
              fail ("not a text file (contains a NUL byte)");
            const auto hash = line.find ('#');
            if (hash != std::string::npos)
              line.erase (hash);
            if (line.find_first_not_of (" \t\r") == std::string::npos)
              continue;
            words.clear ();
            words.str (line);
            return true;
          }
        return false;
      }

      [[noreturn]] void
      fail (const std::string &why) const
      {
        throw InputError (filename + ":" + std::to_string (number) + ": " +
                          why);
      }

      const std::string filename;
      std::ifstream     in;
      unsigned int      number = 0;
    };

    long long
    integer (const std::string &token, Lines &lines, const char *what)
    {
      char *end             = nullptr;
      errno                 = 0;
      const long long value = std::strtoll (token.c_str (), &end, 10);
      if (token.empty () || *end != '\0' || errno == ERANGE)
        lines.fail (std::string ("'") + token + "' is not a whole number (" +
                    what + ")");
      return value;
    }

    // The next three words as a finite point.
    Vec3
    point (std::istringstream &words, Lines &lines)
    {
      Vec3        p;
      std::string token;
      for (int k = 0; k < 3; ++k)
        {
          if (!(words >> token))
            lines.fail ("a vertex needs three coordinates");
          char *end = nullptr;
          p[k]      = std::strtod (token.c_str (), &end);
          if (token.empty () || *end != '\0' || !std::isfinite (p[k]))
            lines.fail ("'" + token + "' is not a finite coordinate");
        }
      return p;
    }
  } // namespace


  PolygonSoup
  read_off (const std::string &filename)
  {
    Lines              lines (filename);
    std::istringstream words;
    std::string        token;
    if (!lines.next (words) || !(words >> token) || token != "OFF")
      lines.fail ("not an OFF file (the first line must be 'OFF')");
    // The counts may follow OFF on its line, or come on the next.
    std::vector<long long> counts;
    while (words >> token)
      counts.push_back (integer (token, lines, "a count"));
    if (counts.empty ())
      {
        if (!lines.next (words))
          lines.fail ("no vertex and facet counts");
        while (words >> token)
          counts.push_back (integer (token, lines, "a count"));
      }
    if (counts.size () < 2 || counts.size () > 3 || counts[0] < 0 ||
        counts[1] < 0 || counts[0] > max_items || counts[1] > max_items)
      lines.fail ("expected 'vertices facets [edges]', each 0 to " +
                  std::to_string (max_items));
    PolygonSoup soup;
    soup.points.reserve (std::size_t (counts[0]));
    for (long long v = 0; v < counts[0]; ++v)
      {
        if (!lines.next (words))
          lines.fail ("the file ends after " + std::to_string (v) + " of " +
                      std::to_string (counts[0]) + " vertices");
        soup.points.push_back (point (words, lines));
      }
    for (long long f = 0; f < counts[1]; ++f)
      {
        if (!lines.next (words))
          lines.fail ("the file ends after " + std::to_string (f) + " of " +
                      std::to_string (counts[1]) + " facets");
        if (!(words >> token))
          lines.fail ("an empty facet");
        const long long n = integer (token, lines, "the facet's node count");
        if (n < 1 || n > 1000)
          lines.fail ("a facet of " + std::to_string (n) + " nodes");
        std::vector<std::size_t> polygon;
        for (long long k = 0; k < n; ++k)
          {
            if (!(words >> token))
              lines.fail ("the facet lists fewer than " + std::to_string (n) +
                          " nodes");
            const long long i = integer (token, lines, "a node index");
            if (i < 0 || i >= counts[0])
              lines.fail ("node index " + token + " is not in 0.." +
                          std::to_string (counts[0] - 1));
            polygon.push_back (std::size_t (i));
          }
        // Anything after the indices is a colour, which cello ignores.
        soup.polygons.push_back (std::move (polygon));
      }
    // More lines than the header counts: a header that was not updated
    // when facets were added, so some facets would be dropped unseen.
    if (lines.next (words))
      lines.fail ("more lines than the header's " + std::to_string (counts[0]) +
                  " vertices and " + std::to_string (counts[1]) +
                  " facets; correct the counts on the line after 'OFF'");
    return soup;
  }


  PolygonSoup
  read_obj (const std::string &filename)
  {
    Lines              lines (filename);
    std::istringstream words;
    std::string        keyword, token;
    PolygonSoup        soup;
    while (lines.next (words))
      {
        words >> keyword;
        if (keyword == "v")
          {
            if (soup.points.size () >= std::size_t (max_items))
              lines.fail ("more than " + std::to_string (max_items) +
                          " vertices");
            soup.points.push_back (point (words, lines));
          }
        else if (keyword == "f")
          {
            std::vector<std::size_t> polygon;
            while (words >> token)
              {
                // "i", "i/t", "i//n" or "i/t/n": the vertex is i, 1-based,
                // or counted back from the last vertex when negative.
                const long long i = integer (token.substr (0, token.find ('/')),
                                             lines,
                                             "a vertex index");
                const long long n =
                  static_cast<long long> (soup.points.size ());
                const long long index = i > 0 ? i - 1 : n + i;
                if (i == 0 || index < 0 || index >= n)
                  lines.fail ("vertex index " + token + " is not among the " +
                              std::to_string (n) + " vertices so far");
                polygon.push_back (std::size_t (index));
                if (polygon.size () > 1000)
                  lines.fail ("a facet of more than 1000 nodes");
              }
            if (polygon.empty ())
              lines.fail ("an empty facet");
            if (soup.polygons.size () >= std::size_t (max_items))
              lines.fail ("more than " + std::to_string (max_items) +
                          " facets");
            soup.polygons.push_back (std::move (polygon));
          }
        else if (keyword != "vn" && keyword != "vt" && keyword != "vp" &&
                 keyword != "o" && keyword != "g" && keyword != "s" &&
                 keyword != "usemtl" && keyword != "mtllib" && keyword != "l")
          lines.fail ("unknown OBJ line '" + keyword + "'");
      }
    return soup;
  }
} // namespace cello
