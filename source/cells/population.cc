#include <cello/cells/population.h>

namespace cello
{
  unsigned int
  Population::add_shape (SurfaceMesh mesh)
  {
    shapes.push_back (std::move (mesh));
    return static_cast<unsigned int> (shapes.size () - 1);
  }


  unsigned int
  Population::add_cell (const unsigned int shape_index,
                        const Vec3        &offset,
                        const unsigned int cell_type,
                        const double       node_mass)
  {
    for (const auto &v : shapes[shape_index].vertices)
      {
        positions.push_back (v + offset);
        velocities.push_back (Vec3::Zero ());
        forces.push_back (Vec3::Zero ());
        masses.push_back (node_mass);
        mobility.push_back (1.0 / node_mass);
        held_direction.push_back (Vec3::Zero ());
        node_owned.push_back (1);
      }
    id.push_back (n_cells ());
    owned.push_back (1);
    shape.push_back (shape_index);
    type.push_back (cell_type);
    first_node.push_back (static_cast<unsigned int> (positions.size ()));
    return n_cells () - 1;
  }


  int
  Population::type_index (const std::string &name) const
  {
    for (std::size_t t = 0; t < type_names.size (); ++t)
      if (type_names[t] == name)
        return int (t);
    return -1;
  }


  unsigned int
  Population::n_facets () const
  {
    unsigned int n = 0;
    for (unsigned int c = 0; c < n_cells (); ++c)
      n += static_cast<unsigned int> (facets_of (c).size ());
    return n;
  }


  double
  Population::volume (const unsigned int cell) const
  {
    // Relative to one of the cell's nodes: the same volume, without the
    // cancellation that coordinates far from the origin would bring.
    const Vec3 *x          = positions.data () + first_node[cell];
    const Vec3  o          = x[0];
    double      six_volume = 0;
    for (const auto &f : facets_of (cell))
      six_volume += (x[f[0]] - o).dot ((x[f[1]] - o).cross (x[f[2]] - o));
    return six_volume / 6.0;
  }


  Vec3
  Population::centroid (const unsigned int cell) const
  {
    Vec3 c = Vec3::Zero ();
    for (unsigned int i = first_node[cell]; i < first_node[cell + 1]; ++i)
      c += positions[i];
    return c / static_cast<double> (first_node[cell + 1] - first_node[cell]);
  }
} // namespace cello
