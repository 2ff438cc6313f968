#include "text_mesh_readers.h"

#include <cello/base/exceptions.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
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


  bool
  is_text_stl (const std::string &filename)
  {
    Lines              lines (filename);
    std::istringstream words;
    std::string        keyword;
    if (!lines.next (words) || !(words >> keyword) || keyword != "solid")
      return false;
    return lines.next (words) && (words >> keyword) &&
           (keyword == "facet" || keyword == "endsolid");
  }


  PolygonSoup
  read_text_stl (const std::string &filename)
  {
    Lines                                        lines (filename);
    std::istringstream                           words;
    std::string                                  keyword, word;
    PolygonSoup                                  soup;
    std::map<std::array<double, 3>, std::size_t> index_of;
    const auto expect = [&] (const char *what) {
      if (!lines.next (words) || !(words >> keyword) || keyword != what)
        lines.fail (std::string ("expected '") + what + "'" +
                    (keyword.empty () ? "" : ", found '" + keyword + "'"));
    };
    lines.next (words); // 'solid NAME' (is_text_stl looked)
    while (true)
      {
        if (!lines.next (words) || !(words >> keyword))
          lines.fail ("the file ends before 'endsolid'");
        if (keyword == "endsolid")
          break;
        if (keyword != "facet")
          lines.fail ("expected 'facet' or 'endsolid', found '" + keyword +
                      "'");
        expect ("outer");
        std::vector<std::size_t> polygon;
        while (true)
          {
            if (!lines.next (words) || !(words >> keyword))
              lines.fail ("the file ends inside a facet");
            if (keyword == "endloop")
              break;
            if (keyword != "vertex")
              lines.fail ("expected 'vertex' or 'endloop', found '" + keyword +
                          "'");
            const Vec3 x = point (words, lines);
            if (words >> word)
              lines.fail ("a vertex has three coordinates, not more");
            const auto [at, added] =
              index_of.emplace (std::array<double, 3>{x[0], x[1], x[2]},
                                soup.points.size ());
            if (added)
              soup.points.push_back (x);
            polygon.push_back (at->second);
            if (polygon.size () > 1000)
              lines.fail ("a facet of more than 1000 nodes");
          }
        expect ("endfacet");
        if (soup.polygons.size () >= std::size_t (max_items))
          lines.fail ("more than " + std::to_string (max_items) + " facets");
        soup.polygons.push_back (std::move (polygon));
      }
    return soup;
  }


  bool
  is_text_ply (const std::string &filename)
  {
    Lines              lines (filename);
    std::istringstream words;
    std::string        keyword, format;
    while (lines.next (words) && (words >> keyword) && keyword != "end_header")
      if (keyword == "format" && (words >> format))
        return format == "ascii";
    return false;
  }


  PolygonSoup
  read_text_ply (const std::string &filename)
  {
    // The header: each element's name, count and scalar properties (a
    // face's list is its first property, as cello's check requires).
    struct Element
    {
      std::string              name;
      long long                count = 0;
      std::vector<std::string> properties;
    };
    Lines                lines (filename);
    std::istringstream   words;
    std::string          keyword, token;
    std::vector<Element> elements;
    while (lines.next (words) && (words >> keyword) && keyword != "end_header")
      if (keyword == "element")
        {
          Element e;
          words >> e.name >> token;
          e.count = integer (token, lines, "an element count");
          if (e.count < 0 || e.count > max_items)
            lines.fail ("element '" + e.name + "' counts " + token + "; 0 to " +
                        std::to_string (max_items) + " allowed");
          elements.push_back (e);
        }
      else if (keyword == "property" && !elements.empty ())
        {
          std::string type, name;
          words >> type;
          if (type == "list")
            words >> token >> token;
          words >> name;
          elements.back ().properties.push_back (name);
        }
    PolygonSoup soup;
    for (const Element &e : elements)
      {
        const auto column = [&e] (const char *name) {
          for (std::size_t k = 0; k < e.properties.size (); ++k)
            if (e.properties[k] == name)
              return long (k);
          return -1L;
        };
        const long x = column ("x"), y = column ("y"), z = column ("z");
        if (e.name == "vertex" && (x < 0 || y < 0 || z < 0))
          throw InputError (filename + ": the vertex element lacks one of the "
                                       "properties x, y, z (in its header)");
        for (long long k = 0; k < e.count; ++k)
          {
            if (!lines.next (words))
              lines.fail ("the file ends in element '" + e.name + "' (" +
                          std::to_string (k) + " of its " +
                          std::to_string (e.count) + " lines)");
            std::vector<std::string> values;
            while (words >> token)
              values.push_back (token);
            if (e.name == "vertex")
              {
                if (values.size () != e.properties.size ())
                  lines.fail ("vertex " + std::to_string (k) + " has " +
                              std::to_string (values.size ()) +
                              " values; the header gives " +
                              std::to_string (e.properties.size ()) +
                              " properties");
                std::istringstream xyz (values[std::size_t (x)] + " " +
                                        values[std::size_t (y)] + " " +
                                        values[std::size_t (z)]);
                soup.points.push_back (point (xyz, lines));
              }
            else if (e.name == "face")
              {
                const long long n =
                  values.empty () ? -1
                                  : integer (values[0], lines, "a node count");
                if (n < 1 || n > 1000 || values.size () < std::size_t (n + 1))
                  lines.fail ("face " + std::to_string (k) + ": expected a " +
                              "node count and as many node indices");
                std::vector<std::size_t> polygon;
                for (long long i = 1; i <= n; ++i)
                  {
                    const long long v =
                      integer (values[std::size_t (i)], lines, "a node index");
                    if (v < 0 || v >= (long long)soup.points.size ())
                      lines.fail ("face " + std::to_string (k) +
                                  " refers to node " + values[std::size_t (i)] +
                                  " of " +
                                  std::to_string (soup.points.size ()));
                    polygon.push_back (std::size_t (v));
                  }
                soup.polygons.push_back (std::move (polygon));
              }
          }
      }
    if (lines.next (words))
      lines.fail ("more lines than the header's elements count");
    return soup;
  }
} // namespace cello
