// The diffusion field's VTK output and its statistics (class in
// diffusion.h).
#include "diffusion.h"

namespace cello
{
  namespace diffusion_field
  {

    std::vector<std::string>
    Diffusion::write_output (const std::string &directory,
                             const unsigned int index,
                             double)
    {
      DataOut<dim> out;
      out.attach_dof_handler (*dof_handler);
      out.add_data_vector (ghosted, "c");
      out.build_patches (degree);
      // deal.II compresses best by default: a quarter of the aggregation
      // scene's wall time went into zlib (output 3.2 s of 10.5). With
      // best_speed, 0.4 s, and the scene's output grows 5.6 → 5.8 MB.
      DataOutBase::VtkFlags flags;
      flags.compression_level = DataOutBase::VtkFlags::best_speed;
      out.set_flags (flags);
      const std::string record =
        out.write_vtu_with_pvtu_record (directory + "/",
                                        "field",
                                        index,
                                        communicator,
                                        5);
      // deal.II declares an active scalar "scalars" that does not exist,
      // so ParaView colours nothing until c is picked: make c the one.
      std::vector<std::string> written{record};
      if (Utilities::MPI::this_mpi_process (communicator) == 0)
        {
          std::ifstream     in (directory + "/" + record);
          std::stringstream text;
          text << in.rdbuf ();
          std::string pvtu = text.str ();
          const auto  at   = pvtu.find ("Scalars=\"scalars\"");
          if (at != std::string::npos)
            {
              pvtu.replace (at, 17, "Scalars=\"c\"");
              write_file_atomically (directory + "/" + record, pvtu);
            }
          // The pieces the record lists, every rank's.
          const std::string source = "Source=\"";
          for (auto from = pvtu.find (source); from != std::string::npos;
               from      = pvtu.find (source, from))
            {
                   from += source.size ();
                   written.push_back (
                pvtu.substr (from, pvtu.find ('"', from) - from));
            }
        }
      return written;
    }


    void
    Diffusion::report (std::vector<std::pair<std::string, double>> &o) const
    {
      o.emplace_back ("field_total_amount", total_amount ());
      o.emplace_back ("field_min", solution.min ());
      o.emplace_back ("field_max", solution.max ());
      o.emplace_back ("field_l2_norm", l2_norm ());
      if (domain.shape != SubstrateDomain::Shape::mesh_file)
        o.emplace_back ("field_l2_error_vs_steady", l2_error_vs_steady ());
      if (gaussian)
        o.emplace_back ("field_l2_error_vs_gaussian", l2_error_vs_gaussian ());
      o.emplace_back ("field_points_outside", double (outside));
      o.emplace_back ("field_solver_iterations", double (iterations));
      o.emplace_back ("field_solver_iterations_total",
                      double (total_iterations));
      o.emplace_back ("field_secretion_rate", secretion_rate);
      o.emplace_back ("field_dofs", double (dof_handler->n_dofs ()));
    }


  } // namespace diffusion_field
} // namespace cello
