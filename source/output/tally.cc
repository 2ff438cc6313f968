#include <cello/output/tally.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace cello
{
  Tally::Column::Column (std::string name_, const Kind kind_)
    : name (std::move (name_))
    , kind (kind_)
    , largest (-std::numeric_limits<double>::infinity ())
  {}


  void
  Tally::Column::add (const double x)
  {
    if (kind == Kind::maximum)
      largest = std::max (largest, x);
    else
      part[0].add (x);
  }


  void
  Tally::Column::add (const double numerator, const double denominator)
  {
    part[0].add (numerator);
    part[1].add (denominator);
  }


  void
  Tally::Column::add (const Vec3 &v)
  {
    for (unsigned int d = 0; d < 3; ++d)
      part[d].add (v[d]);
  }


  void
  Tally::Column::add_cell ()
  {
    part[0].add (1);
  }


  void
  Tally::Column::add_edge (const unsigned int a, const unsigned int b)
  {
    edges.push_back (a);
    edges.push_back (b);
  }


  Tally::Column &
  Tally::declare (const std::string &name, const Kind kind)
  {
    for (Column &c : columns)
      if (c.name == name)
        {
          if (c.kind != kind)
            throw std::logic_error ("the statistics column '" + name +
                                    "' is declared twice, as different kinds");
          return c;
        }
    columns.push_back (Column (name, kind));
    finished = false;
    return columns.back ();
  }


  Tally::Column &
  Tally::sum (const std::string &name)
  {
    return declare (name, Kind::sum);
  }


  Tally::Column &
  Tally::maximum (const std::string &name, const double if_empty)
  {
    Column &c  = declare (name, Kind::maximum);
    c.if_empty = if_empty;
    return c;
  }


  Tally::Column &
  Tally::ratio (const std::string &name)
  {
    return declare (name, Kind::ratio);
  }


  Tally::Column &
  Tally::norm (const std::string &name)
  {
    return declare (name, Kind::norm);
  }


  void
  Tally::value (const std::string &name, const double value)
  {
    declare (name, Kind::value).known = value;
  }


  Tally::Column &
  Tally::components (const std::string &count_name,
                     const std::string &largest_name)
  {
    Column &c     = declare (count_name, Kind::components);
    c.second_name = largest_name;
    return c;
  }


  namespace
  {
    unsigned int
    parts_of (const Tally::Kind kind)
    {
      switch (kind)
        {
          case Tally::Kind::sum:
          case Tally::Kind::components:
            return 1;
          case Tally::Kind::ratio:
            return 2;
          case Tally::Kind::norm:
            return 3;
          default:
            return 0;
        }
    }
  } // namespace


  Tally::Parts
  Tally::parts () const
  {
    Parts p;
    for (const Column &c : columns)
      {
        for (unsigned int k = 0; k < parts_of (c.kind); ++k)
          {
            const auto limbs = c.part[k].limbs ();
            p.limbs.insert (p.limbs.end (), limbs.begin (), limbs.end ());
            p.specials.push_back (c.part[k].special ());
          }
        if (c.kind == Kind::maximum)
          p.maxima.push_back (c.largest);
        if (c.kind == Kind::components)
          p.edges.insert (p.edges.end (), c.edges.begin (), c.edges.end ());
      }
    return p;
  }


  void
  Tally::set_parts (const Parts &combined)
  {
    std::size_t limb = 0, special = 0, maximum = 0;
    for (Column &c : columns)
      {
        for (unsigned int k = 0; k < parts_of (c.kind); ++k)
          {
            std::array<std::int64_t, ExactSum::n_limbs> sum;
            std::copy_n (combined.limbs.begin () + long (limb),
                         sum.size (),
                         sum.begin ());
            limb += sum.size ();
            c.part[k].set_limbs (sum);
            c.part[k].set_special (combined.specials[special++]);
          }
        if (c.kind == Kind::maximum)
          c.largest = combined.maxima[maximum++];
        if (c.kind == Kind::components)
          c.edges.clear ();
      }
    // Every rank's edges: ranks that listed none leave no gap, so they
    // belong to the components columns in order only when there is one.
    std::size_t n_components_columns = 0;
    for (Column &c : columns)
      n_components_columns += c.kind == Kind::components;
    if (n_components_columns > 1)
      throw std::logic_error ("a tally with more than one components column "
                              "cannot be reduced over ranks");
    for (Column &c : columns)
      if (c.kind == Kind::components)
        c.edges.assign (combined.edges.begin (), combined.edges.end ());
    finished = false;
  }


  void
  Tally::finish ()
  {
    for (Column &c : columns)
      {
        if (c.kind != Kind::components)
          continue;
        std::vector<unsigned int> ids (c.edges);
        std::sort (ids.begin (), ids.end ());
        ids.erase (std::unique (ids.begin (), ids.end ()), ids.end ());
        const auto index = [&ids] (const unsigned int id) {
          return unsigned (std::lower_bound (ids.begin (), ids.end (), id) -
                           ids.begin ());
        };
        std::vector<unsigned int> parent (ids.size ());
        std::iota (parent.begin (), parent.end (), 0u);
        const auto root = [&parent] (unsigned int i) {
          while (parent[i] != i)
            i = parent[i] = parent[parent[i]];
          return i;
        };
        for (std::size_t e = 0; e + 1 < c.edges.size (); e += 2)
          {
            const unsigned int x = root (index (c.edges[e]));
            const unsigned int y = root (index (c.edges[e + 1]));
            if (x != y)
              parent[std::max (x, y)] = std::min (x, y);
          }
        std::vector<unsigned int> size (ids.size (), 0);
        c.root.resize (ids.size ());
        for (unsigned int i = 0; i < ids.size (); ++i)
          {
            const unsigned int r = root (i);
            ++size[r];
            c.root[i] = {ids[i], ids[r]};
          }
        unsigned int count = 0, largest = c.part[0].value () > 0 ? 1 : 0;
        for (unsigned int i = 0; i < ids.size (); ++i)
          if (size[i] > 0)
            {
              ++count;
              largest = std::max (largest, size[i]);
            }
        c.n_components      = count;
        c.largest_component = largest;
      }
    finished = true;
  }


  Tally::Observables
  Tally::observables () const
  {
    if (!finished)
      throw std::logic_error ("Tally::observables() before finish()");
    Observables o;
    for (const Column &c : columns)
      switch (c.kind)
        {
          case Kind::sum:
            o.emplace_back (c.name, c.part[0].value ());
            break;
          case Kind::maximum:
            o.emplace_back (c.name,
                            c.largest ==
                                -std::numeric_limits<double>::infinity ()
                              ? c.if_empty
                              : c.largest);
            break;
          case Kind::ratio:
            {
              const double b = c.part[1].value ();
              o.emplace_back (c.name, b != 0 ? c.part[0].value () / b : 0.0);
              break;
            }
          case Kind::norm:
            o.emplace_back (c.name,
                            Vec3 (c.part[0].value (),
                                  c.part[1].value (),
                                  c.part[2].value ())
                              .norm ());
            break;
          case Kind::value:
            o.emplace_back (c.name, c.known);
            break;
          case Kind::components:
            o.emplace_back (c.name, c.n_components);
            o.emplace_back (c.second_name, c.largest_component);
            break;
        }
    return o;
  }


  int
  Tally::component_of (const std::string &count_name,
                       const unsigned int id) const
  {
    for (const Column &c : columns)
      if (c.kind == Kind::components && c.name == count_name)
        {
          const auto at = std::lower_bound (c.root.begin (),
                                            c.root.end (),
                                            std::make_pair (id, 0u),
                                            [] (const auto &a, const auto &b) {
                                              return a.first < b.first;
                                            });
          return at != c.root.end () && at->first == id ? int (at->second) : -1;
        }
    return -1;
  }
} // namespace cello
