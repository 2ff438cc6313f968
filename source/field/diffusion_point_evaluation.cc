// The diffusion field at points: located by lookup on the uniform square
// or through the R-tree of cell boxes, evaluated on the rank that owns
// the cell, and either shared with every rank or returned to the rank
// that asked (class in diffusion.h).
#include "diffusion.h"

namespace cello
{
  namespace diffusion_field
  {

    void
    Diffusion::evaluate_point (const Point<dim> &p, double *e)
    {
      if (!lookup_owned.empty ())
        {
          evaluate_by_lookup (p, e);
          return;
        }
      std::pair<Triangulation<dim>::active_cell_iterator, Point<dim>> found;
      if (!locate (p, found))
        return; // outside the domain, or another rank's
      const DoFHandler<dim>::active_cell_iterator dof_cell (
        triangulation.get (),
        found.first->level (),
        found.first->index (),
        dof_handler.get ());
      Tensor<1, dim> g;
      if (domain.structured ())
        {
          // An axis-parallel square cell: the Jacobian is h I.
          dof_cell->get_dof_indices (dofs);
          const double h = found.first->extent_in_direction (0);
          for (unsigned int k = 0; k < fe->dofs_per_cell; ++k)
            {
              const double u = ghosted[dofs[k]];
              e[0] += u * fe->shape_value (k, found.second);
              g += u * fe->shape_grad (k, found.second) / h;
            }
        }
      else
        {
          dof_cell->get_dof_values (ghosted, local.begin (), local.end ());
          point_evaluation->reinit (found.first,
                                    ArrayView<const Point<dim>> (&found.second,
                                                                 1));
          point_evaluation->evaluate (ArrayView<const double> (local.data (),
                                                               local.size ()),
                                      EvaluationFlags::values |
                                        EvaluationFlags::gradients);
          e[0] = point_evaluation->get_value (0);
          g    = point_evaluation->get_gradient (0);
        }
      e[1] = g[0];
      e[2] = g[1];
      e[3] = 1;
    }


    void
    Diffusion::values_and_gradients (const std::vector<Vec3> &points,
                                     std::vector<double>     &values,
                                     std::vector<Vec3>       &gradients)
    {
      const std::size_t n = points.size ();
      // One array for the MPI sum: value, gradient x, y, found, per point.
      evaluation.assign (4 * n, 0.0);
      dofs.resize (fe->dofs_per_cell);
      local.resize (fe->dofs_per_cell);
      for (std::size_t i = 0; i < n; ++i)
        evaluate_point (Point<dim> (points[i][0] - chemo.centre[0],
                                    points[i][1] - chemo.centre[1]),
                        &evaluation[4 * i]);
      if (Utilities::MPI::n_mpi_processes (communicator) > 1)
        share_evaluations ();
      values.resize (n);
      gradients.resize (n);
      outside = 0;
      for (std::size_t i = 0; i < n; ++i)
        {
          // Zero value and gradient outside the domain, counted.
          outside += evaluation[4 * i + 3] == 0;
          values[i]    = evaluation[4 * i];
          gradients[i] = Vec3 (evaluation[4 * i + 1], evaluation[4 * i + 2], 0);
        }
    }


    void
    Diffusion::compute_rank_boxes ()
    {
      // The union of the owned cells' boxes from the cache's R-tree (the
      // mapping's boxes: a curved boundary cell's bulge is inside).
      BoundingBox<dim> mine;
      bool             any = false;
      for (const auto &[box, cell] : cache->get_cell_bounding_boxes_rtree ())
        if (cell->is_locally_owned ())
          {
            if (any)
              mine.merge_with (box);
            else
              mine = box;
            any = true;
          }
      // An empty part (more ranks than cells) is a box no point is in.
      std::array<double, 2 * dim> corners;
      for (unsigned int d = 0; d < dim; ++d)
        {
          corners[d]       = any ? mine.get_boundary_points ().first[d] : 1;
          corners[dim + d] = any ? mine.get_boundary_points ().second[d] : -1;
        }
      const int ranks = int (Utilities::MPI::n_mpi_processes (communicator));
      std::vector<double> all (2 * dim * std::size_t (ranks));
      MPI_Allgather (corners.data (),
                     2 * dim,
                     MPI_DOUBLE,
                     all.data (),
                     2 * dim,
                     MPI_DOUBLE,
                     communicator);
      const double hair = 1e-9 * domain.half_width;
      rank_boxes.clear ();
      for (int r = 0; r < ranks; ++r)
        {
          Point<dim> lower, upper;
          for (unsigned int d = 0; d < dim; ++d)
            {
              lower[d] = all[2 * dim * r + d] - hair;
              upper[d] = all[2 * dim * r + dim + d] + hair;
            }
          rank_boxes.emplace_back (std::make_pair (lower, upper));
        }
    }


    // A point in this rank's part is evaluated here; the others, and those
    // of the box's edge that another rank owns, go to every other rank
    // whose box holds them (one, but near a part's corner), which
    // evaluates them as values_and_gradients() does and returns value,
    // gradient and whether it owns the point; the owner's answer is taken
    // (locate() gives a point one owner however many ranks see it). Two
    // MPI_Alltoallv of the points that are not this rank's: no rank
    // handles another's points but those in its part.
    void
    Diffusion::values_and_gradients_of_own_points (
      const std::vector<Vec3> &points,
      std::vector<double>     &values,
      std::vector<Vec3>       &gradients)
    {
      const int ranks = int (Utilities::MPI::n_mpi_processes (communicator));
      const int me    = int (Utilities::MPI::this_mpi_process (communicator));
      if (ranks == 1)
        {
          values_and_gradients (points, values, gradients);
          return;
        }
      const std::size_t n = points.size ();
      dofs.resize (fe->dofs_per_cell);
      local.resize (fe->dofs_per_cell);
      evaluation.assign (4 * n, 0.0);
      // (rank, point) of the points to send, in rank order.
      std::vector<std::pair<int, std::size_t>> &to = sent_to;
      to.clear ();
      for (std::size_t i = 0; i < n; ++i)
        {
          const Point<dim> p (points[i][0] - chemo.centre[0],
                              points[i][1] - chemo.centre[1]);
          double          *e = &evaluation[4 * i];
          if (rank_boxes[me].point_inside (p))
            {
              evaluate_point (p, e);
              if (e[3] != 0)
                continue;
            }
          for (int r = 0; r < ranks; ++r)
            if (r != me && rank_boxes[r].point_inside (p))
              to.emplace_back (r, i);
        }
      std::stable_sort (to.begin (), to.end (), [] (auto &a, auto &b) {
        return a.first < b.first;
      });
      points_sent_so_far += to.size ();
      send_counts.assign (ranks, 0);
      send_offsets.assign (ranks, 0);
      send_points.clear ();
      for (const auto &[r, i] : to)
        {
          send_counts[r] += 2;
          send_points.push_back (points[i][0] - chemo.centre[0]);
          send_points.push_back (points[i][1] - chemo.centre[1]);
        }
      for (int r = 1; r < ranks; ++r)
        send_offsets[r] = send_offsets[r - 1] + send_counts[r - 1];
      receive_counts.assign (ranks, 0);
      MPI_Alltoall (send_counts.data (),
                    1,
                    MPI_INT,
                    receive_counts.data (),
                    1,
                    MPI_INT,
                    communicator);
      receive_offsets.assign (ranks, 0);
      for (int r = 1; r < ranks; ++r)
        receive_offsets[r] = receive_offsets[r - 1] + receive_counts[r - 1];
      received_points.resize (std::size_t (receive_offsets.back ()) +
                              std::size_t (receive_counts.back ()));
      MPI_Alltoallv (send_points.data (),
                     send_counts.data (),
                     send_offsets.data (),
                     MPI_DOUBLE,
                     received_points.data (),
                     receive_counts.data (),
                     receive_offsets.data (),
                     MPI_DOUBLE,
                     communicator);
      // Evaluate what came, 4 numbers a point, and send them back.
      const std::size_t m = received_points.size () / 2;
      send_results.assign (4 * m, 0.0);
      for (std::size_t k = 0; k < m; ++k)
        evaluate_point (Point<dim> (received_points[2 * k],
                                    received_points[2 * k + 1]),
                        &send_results[4 * k]);
      for (int r = 0; r < ranks; ++r)
        {
          receive_counts[r] *= 2;
          receive_offsets[r] *= 2;
          send_counts[r] *= 2;
          send_offsets[r] *= 2;
        }
      received_results.resize (2 * send_points.size ());
      MPI_Alltoallv (send_results.data (),
                     receive_counts.data (),
                     receive_offsets.data (),
                     MPI_DOUBLE,
                     received_results.data (),
                     send_counts.data (),
                     send_offsets.data (),
                     MPI_DOUBLE,
                     communicator);
      for (std::size_t k = 0; k < to.size (); ++k)
        {
          const double *e = &received_results[4 * k];
          if (e[3] != 0)
            std::copy (e, e + 4, &evaluation[4 * to[k].second]);
        }
      values.resize (n);
      gradients.resize (n);
      unsigned long mine_outside = 0;
      for (std::size_t i = 0; i < n; ++i)
        {
          // Zero value and gradient outside the domain, counted over ranks.
          mine_outside += evaluation[4 * i + 3] == 0;
          values[i]    = evaluation[4 * i];
          gradients[i] = Vec3 (evaluation[4 * i + 1], evaluation[4 * i + 2], 0);
        }
      outside = Utilities::MPI::sum (mine_outside, communicator);
    }


    // Every rank has evaluated the points it owns (evaluation[4 i + 3] =
    // 1); each sends those, index and value and gradient, to all
    // (MPI_Allgatherv), so that every rank ends with every point's value
    // at 28 bytes a point, against the 64 an MPI sum of the whole array
    // moves. Each point has one owner (locate()), so no value is
    // received twice.
    void
    Diffusion::share_evaluations ()
    {
      const std::size_t n = evaluation.size () / 4;
      shared_index.clear ();
      shared_values.clear ();
      for (std::size_t i = 0; i < n; ++i)
        if (evaluation[4 * i + 3] != 0)
          {
            shared_index.push_back (int (i));
            shared_values.insert (shared_values.end (),
                                  &evaluation[4 * i],
                                  &evaluation[4 * i + 3]);
          }
      const int ranks = int (Utilities::MPI::n_mpi_processes (communicator));
      counts.resize (ranks);
      offsets.resize (ranks);
      const int mine = int (shared_index.size ());
      MPI_Allgather (&mine,
                     1,
                     MPI_INT,
                     counts.data (),
                     1,
                     MPI_INT,
                     communicator);
      int total = 0;
      for (int r = 0; r < ranks; ++r)
        {
          offsets[r] = total;
          total += counts[r];
        }
      all_index.resize (total);
      MPI_Allgatherv (shared_index.data (),
                      mine,
                      MPI_INT,
                      all_index.data (),
                      counts.data (),
                      offsets.data (),
                      MPI_INT,
                      communicator);
      for (int r = 0; r < ranks; ++r)
        {
          counts[r] *= 3;
          offsets[r] *= 3;
        }
      all_values.resize (3 * std::size_t (total));
      MPI_Allgatherv (shared_values.data (),
                      3 * mine,
                      MPI_DOUBLE,
                      all_values.data (),
                      counts.data (),
                      offsets.data (),
                      MPI_DOUBLE,
                      communicator);
      std::fill (evaluation.begin (), evaluation.end (), 0.0);
      for (int k = 0; k < total; ++k)
        {
          double *e = &evaluation[4 * std::size_t (all_index[k])];
          e[0]      = all_values[3 * std::size_t (k)];
          e[1]      = all_values[3 * std::size_t (k) + 1];
          e[2]      = all_values[3 * std::size_t (k) + 2];
          e[3]      = 1;
        }
    }


    // VectorTools::point_value / point_gradient search the whole mesh for
    // every point: the slow reference of the batched path above.
    void
    Diffusion::reference_values_and_gradients (const std::vector<Vec3> &points,
                                               std::vector<double>     &values,
                                               std::vector<Vec3> &gradients)
    {
      values.assign (points.size (), 0.0);
      gradients.assign (points.size (), Vec3::Zero ());
      for (std::size_t i = 0; i < points.size (); ++i)
        {
          const Point<dim> p (points[i][0] - chemo.centre[0],
                              points[i][1] - chemo.centre[1]);
          try
            {
              values[i] =
                VectorTools::point_value (*mapping, *dof_handler, ghosted, p);
              const auto g = VectorTools::point_gradient (*mapping,
                                                          *dof_handler,
                                                          ghosted,
                                                          p);
              gradients[i] = Vec3 (g[0], g[1], 0);
            }
          catch (...)
            {
              // Outside the domain: zero, as in the batched path.
            }
        }
    }


    // The uniformly refined square (no local refinement): a point's cell
    // is found by arithmetic, i = ⌊(x + L)/h⌋, and its DoFs are listed
    // per cell as positions in relevant_values, a plain copy of the
    // locally relevant solution made after each step. No search, no
    // PETSc access per point. Other ranks' cells are marked not owned.
    void
    Diffusion::build_lookup ()
    {
      lookup_owned.clear ();
      if (!domain.structured () || domain.source_refinement != 0)
        return;
      lookup_n                    = 1u << domain.refinement;
      lookup_h                    = 2 * domain.half_width / lookup_n;
      const unsigned int per_cell = fe->dofs_per_cell;
      lookup_owned.assign (std::size_t (lookup_n) * lookup_n, 0);
      lookup_dofs.assign (lookup_owned.size () * per_cell, 0);
      std::vector<types::global_dof_index> cell_dofs (per_cell);
      for (const auto &cell : dof_handler->active_cell_iterators ())
        if (cell->is_locally_owned ())
          {
            const auto i =
              unsigned ((cell->center ()[0] + domain.half_width) / lookup_h);
            const auto j =
              unsigned ((cell->center ()[1] + domain.half_width) / lookup_h);
            const std::size_t c = i + std::size_t (lookup_n) * j;
            lookup_owned[c]     = 1;
            cell->get_dof_indices (cell_dofs);
            for (unsigned int k = 0; k < per_cell; ++k)
              lookup_dofs[c * per_cell + k] =
                unsigned (relevant.index_within_set (cell_dofs[k]));
          }
    }


    void
    Diffusion::copy_relevant_values ()
    {
      if (lookup_owned.empty ())
        return;
      // One array access for all (element by element, a PETSc vector
      // costs about half a microsecond an entry).
      if (relevant_indices.empty ())
        relevant.fill_index_vector (relevant_indices);
      relevant_values.resize (relevant_indices.size ());
      ghosted.extract_subvector_to (relevant_indices, relevant_values);
    }


    // The cell that holds @p p and p's reference point there, if this
    // rank owns that cell. The candidates are the cells whose bounding
    // boxes (the mapping's, so curved cells included) hold p, from the
    // R-tree of the local mesh's active cells: O(log cells), and a point
    // in another rank's part meets only the coarse artificial cells
    // there and is dismissed without any search. Of the owned and ghost
    // cells that hold p (to 1e-10 of the reference cell), the one of the
    // lowest CellId is chosen: a point on an edge between cells of two
    // ranks has the same owner seen from either rank, and from one rank
    // alone, so it is evaluated once, in the same cell, on any number of
    // ranks.
    bool
    Diffusion::locate (
      const Point<dim>                                                &p,
      std::pair<Triangulation<dim>::active_cell_iterator, Point<dim>> &found)
    {
      candidates.clear ();
      cache->get_cell_bounding_boxes_rtree ().query (
        boost::geometry::index::intersects (p),
        std::back_inserter (candidates));
      bool   any = false;
      CellId best;
      for (const auto &[box, cell] : candidates)
        {
          if (cell->is_artificial () || (any && !(cell->id () < best)))
            continue;
          Point<dim> unit;
          try
            {
              unit = mapping->transform_real_to_unit_cell (cell, p);
            }
          catch (const Mapping<dim>::ExcTransformationFailed &)
            {
              continue;
            }
          if (!GeometryInfo<dim>::is_inside_unit_cell (unit, 1e-10))
            continue;
          any   = true;
          best  = cell->id ();
          found = {cell, unit};
        }
      return any && found.first->is_locally_owned ();
    }


    // Value and gradient at p into e[0..3] (e[3] = 1 when found here).
    void
    Diffusion::evaluate_by_lookup (const Point<dim> &p, double *e) const
    {
      const double u = (p[0] + domain.half_width) / lookup_h,
                   v = (p[1] + domain.half_width) / lookup_h;
      if (!(u >= 0 && v >= 0 && u <= lookup_n && v <= lookup_n))
        return; // outside the square
      const unsigned int i = std::min (unsigned (u), lookup_n - 1),
                         j = std::min (unsigned (v), lookup_n - 1);
      const std::size_t c  = i + std::size_t (lookup_n) * j;
      if (!lookup_owned[c])
        return; // another rank's
      const Point<dim>    unit (u - i, v - j);
      const unsigned int  per_cell = fe->dofs_per_cell;
      const unsigned int *cell     = &lookup_dofs[c * per_cell];
      double              value = 0, gx = 0, gy = 0;
      if (degree == 1)
        {
          // Bilinear, DoFs at the vertices (0,0), (1,0), (0,1), (1,1).
          const double c0 = relevant_values[cell[0]],
                       c1 = relevant_values[cell[1]],
                       c2 = relevant_values[cell[2]],
                       c3 = relevant_values[cell[3]];
          const double x = unit[0], y = unit[1];
          value = c0 * (1 - x) * (1 - y) + c1 * x * (1 - y) + c2 * (1 - x) * y +
                  c3 * x * y;
          gx = ((c1 - c0) * (1 - y) + (c3 - c2) * y) / lookup_h;
          gy = ((c2 - c0) * (1 - x) + (c3 - c1) * x) / lookup_h;
        }
      else
        for (unsigned int k = 0; k < per_cell; ++k)
          {
            const double u_k = relevant_values[cell[k]];
            value += u_k * fe->shape_value (k, unit);
            const auto g = fe->shape_grad (k, unit);
            gx += u_k * g[0] / lookup_h;
            gy += u_k * g[1] / lookup_h;
          }
      e[0] = value;
      e[1] = gx;
      e[2] = gy;
      e[3] = 1;
    }


  } // namespace diffusion_field
} // namespace cello
