// Cytoskeleton links (Promayon et al. 2003, §3.1): LAF springs between
// listed node pairs of every cell, each pulling its two nodes towards the
// link's rest length: F_i = k (|d| − L) d/|d| with d = x_j − x_i, and −F_i
// on node j.
//
// The links file lists one link a line, "i j" (rest length = the distance
// in the initial shape) or "i j L"; '#' starts a comment.
#include <cello/base/exceptions.h>
#include <cello/base/input_file.h>
#include <cello/cells/laf.h>
#include <cello/effects/interface.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace cello
{
  namespace
  {
    struct Link
    {
      unsigned int i, j;
      double       rest_length; ///< < 0: take it from the initial shape
    };

    std::vector<Link>
    read_links (const std::string &filename)
    {
      check_input_file (filename, "links", std::uintmax_t (64) << 20);
      std::ifstream     in (filename);
      std::vector<Link> links;
      std::string       line;
      unsigned int      number = 0;
      while (std::getline (in, line))
        {
          ++number;
          line = line.substr (0, line.find ('#'));
          std::istringstream       words (line);
          std::vector<std::string> w;
          for (std::string word; words >> word;)
            w.push_back (word);
          if (w.empty ())
            continue;
          // Node numbers in range before they become unsigned (a number
          // beyond it would wrap around to another node).
          const auto node = [&] (const std::string &word) {
            char *end    = nullptr;
            errno        = 0;
            const long n = std::strtol (word.c_str (), &end, 10);
            return *end == '\0' && errno == 0 && n >= 0 &&
                       n <= long (std::numeric_limits<unsigned int>::max () / 2)
                     ? n
                     : -1L;
          };
          const long i  = node (w[0]);
          const long j  = w.size () > 1 ? node (w[1]) : -1;
          double     L  = -1;
          bool       ok = true;
          if (w.size () == 3)
            {
              char *end = nullptr;
              L         = std::strtod (w[2].c_str (), &end);
              ok        = *end == '\0' && L > 0 && std::isfinite (L);
            }
          if (!ok || w.size () < 2 || w.size () > 3 || i < 0 || j < 0 || i == j)
            throw InputError (location_prefix (filename, number) +
                              "expected 'i j' or 'i j rest_length' with two "
                              "different node numbers (0 to 2^31) and a "
                              "positive, finite length");
          links.push_back (
            {static_cast<unsigned int> (i), static_cast<unsigned int> (j), L});
        }
      if (links.empty ())
        throw InputError (filename + ": no links");
      return links;
    }


    class Cytoskeleton : public Effect
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        section.declare ("Links file",
                         "",
                         Pattern::text (),
                         "",
                         "File of node pairs 'i j [rest length]' linked in "
                         "every cell, relative to the parameter file.");
        section.declare ("Stiffness",
                         "10",
                         Pattern::real (0),
                         "pN/µm",
                         "Stiffness k of every link.");
      }

      explicit Cytoskeleton (const ParameterValues &section)
        : section (section)
        , k (section.get_double ("Stiffness"))
      {
        if (section.get ("Links file").empty ())
          section.fail ("Links file", "name the file of node pairs");
        try
          {
            links = read_links (section.get_path ("Links file"));
          }
        catch (const InputError &e)
          {
            section.fail ("Links file", e.what ());
          }
      }

      void
      initialize (Population &p) override
      {
        std::vector<unsigned int> degree;
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          {
            const unsigned int first = p.first_node[c];
            const unsigned int n     = p.first_node[c + 1] - first;
            degree.assign (n, 0);
            for (const auto &link : links)
              {
                if (link.i >= n || link.j >= n)
                  section.fail ("Links file",
                                "link " + std::to_string (link.i) + "-" +
                                  std::to_string (link.j) +
                                  " names a node the " + std::to_string (n) +
                                  "-node cell " + std::to_string (c) +
                                  " does not have");
                ++degree[link.i];
                ++degree[link.j];
                const double L = link.rest_length > 0
                                   ? link.rest_length
                                   : (p.positions[first + link.j] -
                                      p.positions[first + link.i])
                                       .norm ();
                pairs.push_back ({first + link.i, first + link.j, L});
              }
            // A link adds at most 2 k to the row sum of each of its ends.
            for (const unsigned int d : degree)
              stiffness_bound = std::max (stiffness_bound, 2 * k * d);
          }
      }

      void
      add_forces (Population &p, const StepContext &) override
      {
        for (const auto &link : pairs)
          {
            const Vec3   d      = p.positions[link.j] - p.positions[link.i];
            const double length = d.norm ();
            const Vec3   target =
              p.positions[link.j] - (link.rest_length / length) * d;
            const Vec3 force =
              linear_actuator_force (k, target, p.positions[link.i]);
            p.forces[link.i] += force;
            p.forces[link.j] -= force;
          }
      }

      double
      stiffness (const Population &) const override
      {
        return stiffness_bound;
      }

      void
      report (const Population &p, Tally &t) const override
      {
        Tally::Column &strain = t.maximum ("links_max_strain");
        for (const auto &link : pairs)
          if (p.node_owned[link.i])
            strain.add (
              std::abs ((p.positions[link.j] - p.positions[link.i]).norm () /
                          link.rest_length -
                        1));
      }

    private:
      const ParameterValues section;
      const double          k;
      std::vector<Link>     links;
      std::vector<Link>     pairs; ///< global node numbers, rest lengths set
      double                stiffness_bound = 0;
    };
  } // namespace

  CELLO_REGISTER_EFFECT (Cytoskeleton,
                         "cytoskeleton",
                         "Cytoskeleton",
                         "LAF springs with rest lengths between listed node "
                         "pairs of every cell")
} // namespace cello
