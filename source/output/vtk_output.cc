#include <cello/output/atomic_file.h>
#include <cello/output/vtk_output.h>

#include <ostream>

namespace cello
{
  namespace
  {
    void
    write_vectors (std::ostream            &out,
                   const std::string       &name,
                   const std::vector<Vec3> &data)
    {
      out << "<DataArray type=\"Float64\" Name=\"" << name
          << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
      for (const auto &v : data)
        out << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
      out << "</DataArray>\n";
    }
  } // namespace


  void
  write_cells_vtp (const Population &population, const std::string &path)
  {
    AtomicFile    file (path);
    std::ostream &out = file.stream ();
    out.precision (10);
    const unsigned int n_facets = population.n_facets ();
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"PolyData\" version=\"1.0\" "
           "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        << "<PolyData>\n"
        << "<Piece NumberOfPoints=\"" << population.n_nodes ()
        << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
           "NumberOfPolys=\""
        << n_facets << "\">\n";

    out << "<PointData Vectors=\"velocity\">\n";
    write_vectors (out, "velocity", population.velocities);
    write_vectors (out, "force", population.forces);
    out << "</PointData>\n";

    out << "<CellData Scalars=\"cell_id\">\n"
        << "<DataArray type=\"Int32\" Name=\"cell_id\" format=\"ascii\">\n";
    for (unsigned int c = 0; c < population.n_cells (); ++c)
      for (std::size_t f = 0; f < population.facets_of (c).size (); ++f)
        out << c << '\n';
    out << "</DataArray>\n"
        << "<DataArray type=\"Int32\" Name=\"type\" format=\"ascii\">\n";
    for (unsigned int c = 0; c < population.n_cells (); ++c)
      for (std::size_t f = 0; f < population.facets_of (c).size (); ++f)
        out << population.type[c] << '\n';
    out << "</DataArray>\n"
        << "<DataArray type=\"Int32\" Name=\"aggregate\" format=\"ascii\">\n";
    for (unsigned int c = 0; c < population.n_cells (); ++c)
      for (std::size_t f = 0; f < population.facets_of (c).size (); ++f)
        out << (c < population.aggregate.size () ? population.aggregate[c] : -1)
            << '\n';
    out << "</DataArray>\n"
        << "<DataArray type=\"Float64\" Name=\"volume\" format=\"ascii\">\n";
    for (unsigned int c = 0; c < population.n_cells (); ++c)
      {
        const double volume = population.volume (c);
        for (std::size_t f = 0; f < population.facets_of (c).size (); ++f)
          out << volume << '\n';
      }
    out << "</DataArray>\n</CellData>\n";

    out << "<Points>\n";
    write_vectors (out, "positions", population.positions);
    out << "</Points>\n";

    out
      << "<Polys>\n"
      << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (unsigned int c = 0; c < population.n_cells (); ++c)
      for (const auto &f : population.facets_of (c))
        out << population.first_node[c] + f[0] << ' '
            << population.first_node[c] + f[1] << ' '
            << population.first_node[c] + f[2] << '\n';
    out << "</DataArray>\n"
        << "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (unsigned int i = 1; i <= n_facets; ++i)
      out << 3 * i << '\n';
    out << "</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
    file.commit ();
  }


  void
  PvdSeries::add (const double time, const std::string &relative_file)
  {
    items.emplace_back (time, relative_file);
  }


  void
  PvdSeries::write (const std::string &path) const
  {
    AtomicFile    file (path);
    std::ostream &out = file.stream ();
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"Collection\" version=\"0.1\" "
           "byte_order=\"LittleEndian\">\n<Collection>\n";
    for (const auto &[time, name] : items)
      out << "<DataSet timestep=\"" << time
          << "\" group=\"\" part=\"0\" file=\"" << name << "\"/>\n";
    out << "</Collection>\n</VTKFile>\n";
    file.commit ();
  }
} // namespace cello
