// The diffusion field's state for restarts and failure dumps: its
// checkpoint entries (class in diffusion.h).
#include "diffusion.h"

namespace cello
{
  namespace diffusion_field
  {

    // The state: time, step count, last dt and, per locally owned cell
    // (by its CellId, which does not depend on the partition), the DoF
    // values of the solution and of the previous one (BDF2), as text
    // with 17 digits (which reads back to the same doubles): one text
    // per rank, gathered on rank 0 into the archive, beside the scalars
    // and the number of rank texts. Loading reads every rank's part, so
    // the number of ranks may change between save and load.
    std::string
    Diffusion::owned_cells_text () const
    {
      const unsigned int         n = fe->dofs_per_cell;
      std::vector<double>        u (n), v (n);
      PETScWrappers::MPI::Vector previous_ghosted (owned,
                                                   relevant,
                                                   communicator);
      previous_ghosted = previous;
      std::ostringstream cells;
      cells.precision (17);
      for (const auto &cell : dof_handler->active_cell_iterators ())
        if (cell->is_locally_owned ())
          {
            cell->get_dof_values (ghosted, u.begin (), u.end ());
            cell->get_dof_values (previous_ghosted, v.begin (), v.end ());
            cells << cell->id ().to_string ();
            for (unsigned int k = 0; k < n; ++k)
              cells << ' ' << u[k] << ' ' << v[k];
            cells << '\n';
          }
      return cells.str ();
    }


    std::string
    Diffusion::meta_text () const
    {
      std::ostringstream meta;
      meta.precision (17);
      meta << "cello diffusion field state\n"
           << Utilities::MPI::n_mpi_processes (communicator) << ' '
           << fe->dofs_per_cell << ' ' << dof_handler->n_dofs () << ' '
           << current_time << ' ' << steps << ' ' << previous_dt << ' '
           << iterations << ' ' << total_iterations << ' ' << outside << ' '
           << step_start << '\n';
      return meta.str ();
    }


    void
    Diffusion::save_state (StateArchive &archive) const
    {
      const auto texts =
        Utilities::MPI::gather (communicator, owned_cells_text (), 0);
      if (Utilities::MPI::this_mpi_process (communicator) != 0)
        return;
      archive.put ("field/state", meta_text ());
      for (std::size_t r = 0; r < texts.size (); ++r)
        archive.put ("field/cells of rank " + std::to_string (r), texts[r]);
    }


    void
    Diffusion::load_state (const StateArchive &archive)
    {
      load_texts ("the checkpoint's field/state",
                  archive.get_text ("field/state"),
                  [&] (const unsigned int f) {
                    return archive.get_text ("field/cells of rank " +
                                             std::to_string (f));
                  });
    }


  } // namespace diffusion_field
} // namespace cello
