#include <cello/base/exceptions.h>
#include <cello/geometry/node_sets.h>

#include <algorithm>
#include <numeric>
#include <sstream>

namespace cello
{
  namespace
  {
    const char *forms =
      "'all', 'lowest K along x|y|z', 'highest K along x|y|z', "
      "'nearest K to X, Y, Z', 'within R of X, Y, Z' or 'nodes I J ...'";

    [[noreturn]] void
    bad (const std::string &selector, const std::string &why)
    {
      throw InputError ("node set '" + selector + "': " + why + "; expected " +
                        forms);
    }

    Vec3
    parse_point (const std::string &selector, std::string text)
    {
      std::replace (text.begin (), text.end (), ',', ' ');
      std::istringstream in (text);
      Vec3               p;
      std::string        rest;
      if (!(in >> p[0] >> p[1] >> p[2]) || (in >> rest))
        bad (selector, "expected a point 'X, Y, Z'");
      return p;
    }

    std::vector<unsigned int>
    first_k (const std::string        &selector,
             std::vector<unsigned int> order,
             const long                k)
    {
      if (k <= 0 || static_cast<std::size_t> (k) > order.size ())
        bad (selector,
             "K must be from 1 to the number of nodes (" +
               std::to_string (order.size ()) + ")");
      order.resize (static_cast<std::size_t> (k));
      std::sort (order.begin (), order.end ());
      return order;
    }
  } // namespace


  std::vector<unsigned int>
  select_nodes (const std::vector<Vec3> &points, const std::string &selector)
  {
    std::vector<unsigned int> all (points.size ());
    std::iota (all.begin (), all.end (), 0u);
    std::istringstream in (selector);
    std::string        word;
    in >> word;
    if (word == "all")
      return all;

    if (word == "lowest" || word == "highest")
      {
        long        k = 0;
        std::string along, axis, rest;
        if (!(in >> k >> along >> axis) || along != "along" || (in >> rest) ||
            axis.size () != 1 || axis[0] < 'x' || axis[0] > 'z')
          bad (selector, "expected '" + word + " K along x|y|z'");
        const int  a   = axis[0] - 'x';
        const bool low = word == "lowest";
        std::stable_sort (all.begin (),
                          all.end (),
                          [&] (unsigned int i, unsigned int j) {
                            return low ? points[i][a] < points[j][a]
                                       : points[i][a] > points[j][a];
                          });
        return first_k (selector, all, k);
      }

    if (word == "nearest")
      {
        long        k = 0;
        std::string to;
        if (!(in >> k >> to) || to != "to")
          bad (selector, "expected 'nearest K to X, Y, Z'");
        std::string point;
        std::getline (in, point);
        const Vec3 p = parse_point (selector, point);
        std::stable_sort (all.begin (),
                          all.end (),
                          [&] (unsigned int i, unsigned int j) {
                            return (points[i] - p).squaredNorm () <
                                   (points[j] - p).squaredNorm ();
                          });
        return first_k (selector, all, k);
      }

    if (word == "within")
      {
        double      r = 0;
        std::string of;
        if (!(in >> r >> of) || of != "of" || !(r > 0))
          bad (selector, "expected 'within R of X, Y, Z' with R > 0");
        std::string point;
        std::getline (in, point);
        const Vec3                p = parse_point (selector, point);
        std::vector<unsigned int> chosen;
        for (unsigned int i = 0; i < points.size (); ++i)
          if ((points[i] - p).norm () <= r)
            chosen.push_back (i);
        if (chosen.empty ())
          bad (selector, "no node lies within that radius");
        return chosen;
      }

    if (word == "nodes")
      {
        std::vector<unsigned int> chosen;
        long                      i = 0;
        while (in >> i)
          {
            if (i < 0 || static_cast<std::size_t> (i) >= points.size ())
              bad (selector,
                   "node " + std::to_string (i) +
                     " does not exist (the cell has " +
                     std::to_string (points.size ()) + ")");
            chosen.push_back (static_cast<unsigned int> (i));
          }
        if (!in.eof () || chosen.empty ())
          bad (selector, "expected 'nodes I J ...' with node numbers");
        std::sort (chosen.begin (), chosen.end ());
        chosen.erase (std::unique (chosen.begin (), chosen.end ()),
                      chosen.end ());
        return chosen;
      }
    bad (selector, "unknown selector");
  }
} // namespace cello
