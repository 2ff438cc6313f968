// The chemoattractant by finite elements (deal.II): ∂c/∂t = D Δc − λ c + s
// on the substrate (a square or disc around the clump, or a gmsh mesh: see
// substrate_domain.h), with the clump
// a disc source of radius a and rate Q whose edge is a cosine taper of
// width w (at least two cells), zero flux
// or c = 0 on the boundary, FE_Q of degree 1 or 2, and the θ-scheme
// (implicit Euler, or Crank–Nicolson started with two implicit half
// steps, after Rannacher). Matrices are assembled once and reused while
// dt stays the same; PETSc solves with CG, preconditioned by Jacobi or
// BoomerAMG. The mesh lives on a parallel::distributed::Triangulation.
//
// Points are located by arithmetic on the uniform square, elsewhere by an
// R-tree of the cells' bounding boxes (locate()), then the FE field is
// evaluated at the reference point (directly on the square's
// axis-parallel cells, through FEPointEvaluation on others): never
// VectorTools::point_gradient per node, which searches the whole mesh each
// call. Every rank holds every cell of the population, so each evaluates
// the points in its own part of the mesh — a point of another rank's part
// is dismissed in O(log cells), never searched for — and one MPI sum gives
// all ranks every value.
#include <cello/base/exceptions.h>
#include <cello/field/interface.h>
#include <cello/field/scaled_bessel.h>
#include <cello/output/atomic_file.h>

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/petsc_precondition.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/matrix_free/fe_point_evaluation.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/rtree.h>
#include <deal.II/numerics/vector_tools.h>

#include "bessel_k0_table.h"
#include "substrate_domain.h"

#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <unordered_map>

namespace cello
{
  // PETSc needs MPI; a run that names no diffusion field and runs on one
  // process never starts it. deal.II starts both (and ends them at exit).
  void
  start_mpi ()
  {
    int initialised = 0;
    MPI_Initialized (&initialised);
    if (initialised)
      return;
    static int    argc   = 1;
    static char   name[] = "cello";
    static char  *args[] = {name, nullptr};
    static char **argv   = args;
    static std::unique_ptr<dealii::Utilities::MPI::MPI_InitFinalize> mpi =
      std::make_unique<dealii::Utilities::MPI::MPI_InitFinalize> (argc,
                                                                   argv,
                                                                   1);
  }

  namespace
  {
    using namespace dealii;
    constexpr int dim = 2;

    void
    ensure_mpi ()
    {
      start_mpi ();
    }


    class Diffusion : public Field
    {
    public:
      static void
      declare_parameters (SectionSpec &section)
      {
        SubstrateDomain::declare_parameters (section);
        section.declare ("Degree",
                         "1",
                         Pattern::integer (1, 2),
                         "",
                         "Polynomial degree of FE_Q.");
        section.declare (
          "Time scheme",
          "Crank-Nicolson",
          Pattern::selection ({"implicit Euler", "Crank-Nicolson", "BDF2"}),
          "",
          "Implicit Euler (order 1); Crank–Nicolson (order 2), whose first "
          "step is two implicit Euler half steps (Rannacher) against the "
          "oscillations of rough data; BDF2 (order 2, L-stable), started by "
          "one implicit Euler step.");
        section.declare ("Rannacher start",
                         "true",
                         Pattern::boolean (),
                         "",
                         "Crank–Nicolson only: the first step as two implicit "
                         "Euler half steps, which damps the oscillations CN "
                         "leaves on discontinuous data (the stability suite "
                         "shows them with false).");
        section.declare ("Initial condition",
                         "zero",
                         Pattern::selection ({"zero", "gaussian", "box"}),
                         "",
                         "c at t = 0: zero, or a Gaussian of amount M and "
                         "width σ0 at the clump centre (the heat kernel at "
                         "t0 = σ0²/(2D); with Source rate 0 the field then "
                         "reports its L2 distance to the exact kernel, "
                         "field_l2_error_vs_gaussian), or 'box': M spread "
                         "evenly over the square |x|, |y| < σ0, a "
                         "discontinuous state.");
        section.declare ("Lumped mass",
                         "false",
                         Pattern::boolean (),
                         "",
                         "Row-sum lumping of the mass matrix: with implicit "
                         "Euler on these square meshes the system is then an "
                         "M-matrix and c stays non-negative.");
        section.declare ("Initial amount",
                         "1",
                         Pattern::real (0),
                         "amount",
                         "M of the Gaussian initial condition.");
        section.declare ("Initial width",
                         "50",
                         Pattern::real (0),
                         "µm",
                         "σ0 of the Gaussian initial condition.");
        section.declare ("Boundary",
                         "zero flux",
                         Pattern::selection ({"zero flux", "zero value"}),
                         "",
                         "On the whole boundary: ∂c/∂n = 0 or c = 0 (but see "
                         "Zero value boundary ids).");
        section.declare ("Zero value boundary ids",
                         "",
                         Pattern::real_list (0, 256, 0, 255),
                         "",
                         "With Boundary = zero flux: the boundary ids (gmsh "
                         "physical ids for a mesh file; 0 on generated "
                         "domains) where c = 0 instead.");
        section.declare ("Preconditioner",
                         "Jacobi",
                         Pattern::selection ({"Jacobi", "BoomerAMG"}),
                         "",
                         "For CG. Jacobi needs no set-up and wins for D dt/h² "
                         "up to about 10; BoomerAMG from about 100.");
        section.declare ("Solver tolerance",
                         "1e-12",
                         Pattern::real (0, 1),
                         "",
                         "Relative residual of each linear solve.");
        section.declare ("Source smoothing",
                         "0",
                         Pattern::real (0),
                         "µm",
                         "Width w of the cosine taper of the clump's edge: the "
                         "source density is full inside r < a − w/2 and zero "
                         "beyond a + w/2. 0 means two cells; a width below two "
                         "cells is refused.");
        section.declare ("Secretion smoothing",
                         "0",
                         Pattern::real (0),
                         "µm",
                         "Two-way coupling: 0 releases each footprint node's "
                         "share as a point source (δ); w > 0 spreads it over "
                         "a disc of radius w with a cosine profile, exactly "
                         "the same amount, so that cells sense a field that "
                         "is smooth at their own sources (second-order Strang "
                         "coupling needs it, doc/accuracy.md).");
        section.declare ("Error annulus",
                         "50, 400",
                         Pattern::real_list (2, 2, 0),
                         "µm",
                         "Inner and outer radius of the annulus on which the "
                         "relative L2 distance to the exact steady field is "
                         "reported (field_l2_error_vs_steady): in the square, "
                         "A K0(r/ℓ) summed over the source and its images in "
                         "the walls; in the disc, A K0(r/ℓ) + B I0(r/ℓ) with B "
                         "from the boundary condition; none for a mesh file. "
                         "Must lie outside the source (and inside the disc).");
      }

      explicit Diffusion (const ParameterValues &section)
        : domain (section)
        , degree (static_cast<unsigned int> (section.get_integer ("Degree")))
        , crank_nicolson (section.get ("Time scheme") == "Crank-Nicolson")
        , bdf2 (section.get ("Time scheme") == "BDF2")
        , gaussian (section.get ("Initial condition") == "gaussian")
        , initial_amount (section.get_double ("Initial amount"))
        , initial_width (section.get_double ("Initial width"))
        , box (section.get ("Initial condition") == "box")
        , lumped (section.get_bool ("Lumped mass"))
        , zero_value (section.get ("Boundary") == "zero value")
        , zero_value_ids (section.get_reals ("Zero value boundary ids"))
        , amg (section.get ("Preconditioner") == "BoomerAMG")
        , tolerance (section.get_double ("Solver tolerance"))
        , annulus (section.get_reals ("Error annulus"))
        , rannacher (section.get_bool ("Rannacher start"))
        , secretion_smoothing (section.get_double ("Secretion smoothing"))
        , section (section)
      {
        if (!(annulus[0] < annulus[1]))
          section.fail ("Error annulus", "give inner < outer radius");
        for (const double id : zero_value_ids)
          if (id != std::floor (id))
            section.fail ("Zero value boundary ids",
                          "lists " + std::to_string (id) +
                            "; boundary ids are whole numbers 0-255");
        if (domain.shape == SubstrateDomain::Shape::disc &&
            annulus[1] > domain.half_width)
          section.fail ("Error annulus",
                        "reaches beyond the disc (radius " +
                          std::to_string (domain.half_width) + " µm)");
      }

      double
      estimated_dofs (const Chemoattractant &c) const override
      {
        // Q_p on n quadrilaterals: about (√n p + 1)² DoFs.
        const double side =
          std::sqrt (domain.estimated_cells (c.source_radius)) * degree;
        return (side + 1) * (side + 1);
      }

      void
      initialize (const Population &, const Chemoattractant &c) override
      {
        chemo = c;
        ensure_mpi ();
        communicator = MPI_COMM_WORLD;
        triangulation =
          std::make_unique<parallel::distributed::Triangulation<dim>> (
            communicator);
        domain.build (*triangulation, chemo.centre, chemo.source_radius);
        if (domain.structured () && degree == 1)
          mapping = std::make_unique<MappingQ1<dim>> ();
        else
          mapping = std::make_unique<MappingQ<dim>> (degree);
        const double h = mesh_size_at_source ();
        smoothing      = section.get_double ("Source smoothing");
        if (smoothing == 0)
          smoothing = 2 * h;
        if (smoothing < 2 * h * (1 - 1e-12))
          section.fail ("Source smoothing",
                        "is below two cells (h = " + std::to_string (h) +
                          " µm at the source); use at least " +
                          std::to_string (2 * h) + " or 0");
        if (smoothing > 2 * chemo.source_radius)
          section.fail (
            "Source smoothing",
            "the taper, " + std::to_string (smoothing) +
              " µm, is wider than the clump (2 a = " +
              std::to_string (2 * chemo.source_radius) +
              " µm); refine the mesh or enlarge Field/Source radius");
        if (annulus[0] < chemo.source_radius + 0.5 * smoothing)
          section.fail ("Error annulus",
                        "must start outside the source, at r >= a + w/2 = " +
                          std::to_string (chemo.source_radius +
                                          0.5 * smoothing));
        fe          = std::make_unique<FE_Q<dim>> (degree);
        dof_handler = std::make_unique<DoFHandler<dim>> (*triangulation);
        dof_handler->distribute_dofs (*fe);
        owned    = dof_handler->locally_owned_dofs ();
        relevant = DoFTools::extract_locally_relevant_dofs (*dof_handler);

        constraints.clear ();
        constraints.reinit (relevant);
        DoFTools::make_hanging_node_constraints (*dof_handler, constraints);
        for (const auto id : triangulation->get_boundary_ids ())
          if (zero_value || std::find (zero_value_ids.begin (),
                                       zero_value_ids.end (),
                                       double (id)) != zero_value_ids.end ())
            VectorTools::interpolate_boundary_values (
              *mapping,
              *dof_handler,
              id,
              Functions::ZeroFunction<dim> (),
              constraints);
        constraints.close ();

        DynamicSparsityPattern dsp (relevant);
        DoFTools::make_sparsity_pattern (*dof_handler, dsp, constraints, false);
        SparsityTools::distribute_sparsity_pattern (dsp,
                                                    owned,
                                                    communicator,
                                                    relevant);
        mass.reinit (owned, owned, dsp, communicator);
        stiffness.reinit (owned, owned, dsp, communicator);
        system.reinit (owned, owned, dsp, communicator);
        solution.reinit (owned, communicator);
        ghosted.reinit (owned, relevant, communicator);
        source.reinit (owned, communicator);
        secretion.reinit (owned, communicator);
        for (auto &v : scratch)
          v.reinit (owned, communicator);
        weights.reinit (owned, communicator);
        previous.reinit (owned, communicator);
        assemble ();
        if (gaussian || box)
          {
            const double w = initial_width;
            VectorTools::interpolate (*mapping,
                                      *dof_handler,
                                      ScalarFunctionFromFunctionObject<dim> (
                                        [this, w] (const Point<dim> &x) {
                                          if (box)
                                            return std::abs (x[0]) < w &&
                                                       std::abs (x[1]) < w
                                                     ? initial_amount /
                                                         (4 * w * w)
                                                     : 0.0;
                                          return gaussian_kernel (x, 0);
                                        }),
                                      solution);
            constraints.distribute (solution);
            ghosted = solution;
          }
        cache =
          std::make_unique<GridTools::Cache<dim>> (*triangulation, *mapping);
        point_evaluation =
          std::make_unique<FEPointEvaluation<1, dim>> (*mapping,
                                                       *fe,
                                                       update_values |
                                                         update_gradients);
        tabulate_reference ();
        build_lookup ();
        copy_relevant_values ();
      }

      void
      advance (const double time, const double dt) override
      {
        step_start = time;
        if (crank_nicolson && steps == 0 && rannacher)
          {
            // Rannacher: the first step as two implicit Euler half steps.
            theta_step (0.5 * dt, 1.0);
            theta_step (0.5 * dt, 1.0);
          }
        else if (crank_nicolson)
          theta_step (dt, 0.5);
        else if (bdf2 && steps > 0 && dt == previous_dt)
          bdf2_step (dt);
        else
          theta_step (dt, 1.0);
        ++steps;
        previous_dt  = dt;
        current_time = time + dt;
        ghosted      = solution;
        copy_relevant_values ();
      }

      bool
      supports_secretion () const override
      {
        return true;
      }

      // δ sources: ∫ s φ_i = Σ_p rate_p φ_i(x_p), assembled on the rank
      // that owns x_p's cell. A search per point: there are only the
      // footprint nodes, a few per cell.
      void
      set_secretion (const std::vector<Vec3>   &points,
                     const std::vector<double> &rates) override
      {
        if (secretion_smoothing > 0)
          {
            set_smoothed_secretion (points, rates);
            return;
          }
        secretion                   = 0;
        secreting                   = !points.empty ();
        double             released = 0;
        const unsigned int n        = fe->dofs_per_cell;
        Vector<double>     cell_vector (n);
        dofs.resize (n);
        for (std::size_t i = 0; i < points.size (); ++i)
          {
            const Point<dim> p (points[i][0] - chemo.centre[0],
                                points[i][1] - chemo.centre[1]);
            std::pair<Triangulation<dim>::active_cell_iterator, Point<dim>>
              found;
            if (!locate (p, found))
              continue;
            const DoFHandler<dim>::active_cell_iterator dof_cell (
              triangulation.get (),
              found.first->level (),
              found.first->index (),
              dof_handler.get ());
            dof_cell->get_dof_indices (dofs);
            for (unsigned int k = 0; k < n; ++k)
              cell_vector (k) = rates[i] * fe->shape_value (k, found.second);
            constraints.distribute_local_to_global (cell_vector,
                                                    dofs,
                                                    secretion);
            released += rates[i];
          }
        secretion.compress (VectorOperation::add);
        secretion_rate = Utilities::MPI::sum (released, communicator);
      }

      // Secretion smoothing w > 0: each point releases its rate through
      // the kernel K(r) ∝ 1 + cos(π r / w), r < w, instead of a δ. The
      // kernel is normalised by its own quadrature on the mesh (summed over
      // ranks), so the released amount is exactly the rate, also where the
      // disc leaves the domain; a disc wholly outside releases nothing.
      // A cell's nodes then sense a field that is smooth at their own
      // sources, which a δ's logarithmic singularity is not.
      void
      set_smoothed_secretion (const std::vector<Vec3>   &points,
                              const std::vector<double> &rates)
      {
        secretion                 = 0;
        secreting                 = !points.empty ();
        const double            w = secretion_smoothing;
        const QGauss<dim>       quadrature (degree + 2);
        FEValues<dim>           fe_values (*mapping,
                                 *fe,
                                 quadrature,
                                 update_values | update_JxW_values |
                                   update_quadrature_points);
        const unsigned int      n = fe->dofs_per_cell;
        std::vector<Point<dim>> centres;
        for (const Vec3 &x : points)
          centres.emplace_back (x[0] - chemo.centre[0], x[1] - chemo.centre[1]);
        const auto kernel = [w] (const double r) {
          return r < w ? 1 + std::cos (M_PI * r / w) : 0.0;
        };
        // Pass 1: the discrete integral of each point's kernel; pass 2:
        // the right-hand side with rate / integral.
        std::vector<double>                  weight (points.size (), 0.0);
        std::vector<std::size_t>             near; // the points a cell sees
        Vector<double>                       cell_vector (n);
        std::vector<types::global_dof_index> cell_dofs (n);
        for (int pass = 0; pass < 2; ++pass)
          {
            for (const auto &cell : dof_handler->active_cell_iterators ())
              {
                if (!cell->is_locally_owned ())
                  continue;
                const Point<dim> middle = cell->center ();
                const double     reach  = w + cell->diameter ();
                near.clear ();
                for (std::size_t i = 0; i < centres.size (); ++i)
                  if (middle.distance_square (centres[i]) < reach * reach)
                    near.push_back (i);
                if (near.empty ())
                  continue;
                fe_values.reinit (cell);
                cell_vector = 0;
                for (unsigned int q = 0; q < quadrature.size (); ++q)
                  {
                    const Point<dim> &x = fe_values.quadrature_point (q);
                    double            f = 0;
                    for (const std::size_t i : near)
                      {
                        const double k = kernel (x.distance (centres[i]));
                        if (k == 0)
                          continue;
                        if (pass == 0)
                          weight[i] += k * fe_values.JxW (q);
                        else
                          f += rates[i] * k / weight[i];
                      }
                    if (pass == 1)
                      for (unsigned int j = 0; j < n; ++j)
                        cell_vector (j) +=
                          f * fe_values.shape_value (j, q) * fe_values.JxW (q);
                  }
                if (pass == 1)
                  {
                    cell->get_dof_indices (cell_dofs);
                    constraints.distribute_local_to_global (cell_vector,
                                                            cell_dofs,
                                                            secretion);
                  }
              }
            if (pass == 0)
              Utilities::MPI::sum (weight, communicator, weight);
          }
        double released = 0;
        for (std::size_t i = 0; i < points.size (); ++i)
          if (weight[i] > 0)
            released += rates[i];
        secretion.compress (VectorOperation::add);
        secretion_rate = released;
      }

      // Every rank evaluates the points in its part of the mesh and all
      // ranks receive every value (share_evaluations()).
      bool
      evaluation_is_collective () const override
      {
        return true;
      }

      void
      values_and_gradients (const std::vector<Vec3> &points,
                            std::vector<double>     &values,
                            std::vector<Vec3>       &gradients) override
      {
        const std::size_t n = points.size ();
        // One array for the MPI sum: value, gradient x, y, found, per point.
        evaluation.assign (4 * n, 0.0);
        dofs.resize (fe->dofs_per_cell);
        local.resize (fe->dofs_per_cell);
        for (std::size_t i = 0; i < n; ++i)
          {
            const Point<dim> p (points[i][0] - chemo.centre[0],
                                points[i][1] - chemo.centre[1]);
            if (!lookup_owned.empty ())
              {
                evaluate_by_lookup (p, &evaluation[4 * i]);
                continue;
              }
            std::pair<Triangulation<dim>::active_cell_iterator, Point<dim>>
              found;
            if (!locate (p, found))
              continue; // outside the domain, or another rank's
            const DoFHandler<dim>::active_cell_iterator dof_cell (
              triangulation.get (),
              found.first->level (),
              found.first->index (),
              dof_handler.get ());
            double        *e = &evaluation[4 * i];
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
                dof_cell->get_dof_values (ghosted,
                                          local.begin (),
                                          local.end ());
                point_evaluation->reinit (
                  found.first,
                  ArrayView<const Point<dim>> (&found.second, 1));
                point_evaluation->evaluate (
                  ArrayView<const double> (local.data (), local.size ()),
                  EvaluationFlags::values | EvaluationFlags::gradients);
                e[0] = point_evaluation->get_value (0);
                g    = point_evaluation->get_gradient (0);
              }
            e[1] = g[0];
            e[2] = g[1];
            e[3] = 1;
          }
        if (Utilities::MPI::n_mpi_processes (communicator) > 1)
          share_evaluations ();
        values.resize (n);
        gradients.resize (n);
        outside = 0;
        for (std::size_t i = 0; i < n; ++i)
          {
            // Zero value and gradient outside the domain, counted.
            outside += evaluation[4 * i + 3] == 0;
            values[i] = evaluation[4 * i];
            gradients[i] =
              Vec3 (evaluation[4 * i + 1], evaluation[4 * i + 2], 0);
          }
      }

      // Every rank has evaluated the points it owns (evaluation[4 i + 3] =
      // 1); each sends those, index and value and gradient, to all
      // (MPI_Allgatherv), so that every rank ends with every point's value
      // at 28 bytes a point, against the 64 an MPI sum of the whole array
      // moves. Each point has one owner (locate()), so no value is
      // received twice.
      void
      share_evaluations ()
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
      reference_values_and_gradients (const std::vector<Vec3> &points,
                                      std::vector<double>     &values,
                                      std::vector<Vec3> &gradients) override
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

      // The state: time, step count, last dt and, per locally owned cell
      // (by its CellId, which does not depend on the partition), the DoF
      // values of the solution and of the previous one (BDF2), as text
      // with 17 digits (which reads back to the same doubles). save()
      // writes one file per rank, PREFIX.field.RANK, and PREFIX.field with
      // the scalars and the number of rank files; a checkpoint holds the
      // same texts, gathered on rank 0. Loading reads every rank's part,
      // so the number of ranks may change between save and load.
      std::string
      owned_cells_text () const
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
      meta_text () const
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
      save (const std::string &prefix) const override
      {
        const unsigned int rank =
          Utilities::MPI::this_mpi_process (communicator);
        write_file_atomically (prefix + ".field." + std::to_string (rank),
                               owned_cells_text ());
        if (rank == 0)
          write_file_atomically (prefix + ".field", meta_text ());
      }

      void
      load (const std::string &prefix) override
      {
        std::ifstream     meta_file (prefix + ".field");
        std::stringstream meta;
        meta << meta_file.rdbuf ();
        load_texts (prefix + ".field", meta.str (), [&] (const unsigned int f) {
          std::ifstream in (prefix + ".field." + std::to_string (f));
          if (!in)
            throw InputError ("cannot read " + prefix + ".field." +
                              std::to_string (f));
          std::stringstream text;
          text << in.rdbuf ();
          return text.str ();
        });
      }

      void
      save_state (StateArchive &archive) const override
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
      load_state (const StateArchive &archive) override
      {
        load_texts ("the checkpoint's field/state",
                    archive.get_text ("field/state"),
                    [&] (const unsigned int f) {
                      return archive.get_text ("field/cells of rank " +
                                               std::to_string (f));
                    });
      }

      // @p part(f): the cells' text of saved rank f.
      template <typename Part>
      void
      load_texts (const std::string &where,
                  const std::string &meta_text,
                  const Part        &part)
      {
        std::istringstream      meta (meta_text);
        std::string             title;
        unsigned int            files = 0, per_cell = 0;
        types::global_dof_index n_dofs = 0;
        std::getline (meta, title);
        if (!(meta >> files >> per_cell >> n_dofs >> current_time >> steps >>
              previous_dt) ||
            title != "cello diffusion field state")
          throw InputError (where + ": not a saved diffusion field");
        // The solver's counts and the points outside the domain, for the
        // observables (not in the state of versions before checkpoints).
        meta >> iterations >> total_iterations >> outside >> step_start;
        if (per_cell != fe->dofs_per_cell || n_dofs != dof_handler->n_dofs ())
          throw InputError (where + ": saved with " + std::to_string (n_dofs) +
                            " DoFs; this scene's field has " +
                            std::to_string (dof_handler->n_dofs ()) +
                            " (load it into the scene that saved it)");
        std::unordered_map<std::string, std::vector<double>> saved;
        for (unsigned int f = 0; f < files; ++f)
          {
            std::istringstream in (part (f));
            std::string        id;
            while (in >> id)
              {
                std::vector<double> values (2 * per_cell);
                for (double &x : values)
                  in >> x;
                saved.emplace (id, std::move (values));
              }
          }
        std::vector<types::global_dof_index> cell_dofs (per_cell);
        for (const auto &cell : dof_handler->active_cell_iterators ())
          if (cell->is_locally_owned ())
            {
              const auto it = saved.find (cell->id ().to_string ());
              if (it == saved.end ())
                throw InputError (where + ": no state for cell " +
                                  cell->id ().to_string () +
                                  " (saved from another mesh)");
              cell->get_dof_indices (cell_dofs);
              for (unsigned int k = 0; k < per_cell; ++k)
                if (owned.is_element (cell_dofs[k]))
                  {
                    solution (cell_dofs[k]) = it->second[2 * k];
                    previous (cell_dofs[k]) = it->second[2 * k + 1];
                  }
            }
        solution.compress (VectorOperation::insert);
        previous.compress (VectorOperation::insert);
        ghosted = solution;
        copy_relevant_values ();
      }

      std::string
      write_output (const std::string &directory,
                    const unsigned int index,
                    double) override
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
          }
        return record;
      }

      void
      report (std::vector<std::pair<std::string, double>> &o) const override
      {
        o.emplace_back ("field_total_amount", total_amount ());
        o.emplace_back ("field_min", solution.min ());
        o.emplace_back ("field_max", solution.max ());
        o.emplace_back ("field_l2_norm", l2_norm ());
        if (domain.shape != SubstrateDomain::Shape::mesh_file)
          o.emplace_back ("field_l2_error_vs_steady", l2_error_vs_steady ());
        if (gaussian)
          o.emplace_back ("field_l2_error_vs_gaussian",
                          l2_error_vs_gaussian ());
        o.emplace_back ("field_points_outside", double (outside));
        o.emplace_back ("field_solver_iterations", double (iterations));
        o.emplace_back ("field_solver_iterations_total",
                        double (total_iterations));
        o.emplace_back ("field_secretion_rate", secretion_rate);
        o.emplace_back ("field_dofs", double (dof_handler->n_dofs ()));
      }

    private:
      // The uniformly refined square (no local refinement): a point's cell
      // is found by arithmetic, i = ⌊(x + L)/h⌋, and its DoFs are listed
      // per cell as positions in relevant_values, a plain copy of the
      // locally relevant solution made after each step. No search, no
      // PETSc access per point. Other ranks' cells are marked not owned.
      void
      build_lookup ()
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
      copy_relevant_values ()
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
      locate (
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
      evaluate_by_lookup (const Point<dim> &p, double *e) const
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
            value = c0 * (1 - x) * (1 - y) + c1 * x * (1 - y) +
                    c2 * (1 - x) * y + c3 * x * y;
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

      // The largest cell size among the cells that touch the source disc,
      // which the taper must span twice.
      double
      mesh_size_at_source () const
      {
        double h = 0;
        for (const auto &cell : triangulation->active_cell_iterators ())
          if (cell->is_locally_owned () &&
              cell->center ().norm () < chemo.source_radius + cell->diameter ())
            h = std::max (h, cell->diameter () / std::sqrt (2.0));
        return Utilities::MPI::max (h, communicator);
      }

      // Mass M, stiffness K (∫∇φ·∇ψ) and the source vector of the smoothed
      // disc, normalised so that its integral is exactly Q.
      void
      assemble ()
      {
        const QGauss<dim>  quadrature (degree + 2);
        FEValues<dim>      fe_values (*mapping,
                                 *fe,
                                 quadrature,
                                 update_values | update_gradients |
                                   update_JxW_values |
                                   update_quadrature_points);
        const unsigned int n = fe->dofs_per_cell;
        FullMatrix<double> cell_mass (n, n), cell_stiffness (n, n);
        Vector<double>     cell_source (n), cell_weights (n);
        std::vector<types::global_dof_index> dofs (n);
        double                               integral = 0;
        for (const auto &cell : dof_handler->active_cell_iterators ())
          if (cell->is_locally_owned ())
            {
              fe_values.reinit (cell);
              cell_mass      = 0;
              cell_stiffness = 0;
              cell_source    = 0;
              cell_weights   = 0;
              for (unsigned int q = 0; q < quadrature.size (); ++q)
                {
                  const double r = fe_values.quadrature_point (q).norm ();
                  const double s = source_profile (r);
                  integral += s * fe_values.JxW (q);
                  for (unsigned int i = 0; i < n; ++i)
                    {
                      for (unsigned int j = 0; j < n; ++j)
                        {
                          cell_mass (i, j) += fe_values.shape_value (i, q) *
                                              fe_values.shape_value (j, q) *
                                              fe_values.JxW (q);
                          cell_stiffness (i, j) += fe_values.shape_grad (i, q) *
                                                   fe_values.shape_grad (j, q) *
                                                   fe_values.JxW (q);
                        }
                      cell_weights (i) +=
                        fe_values.shape_value (i, q) * fe_values.JxW (q);
                      cell_source (i) +=
                        s * fe_values.shape_value (i, q) * fe_values.JxW (q);
                    }
                }
              if (lumped)
                for (unsigned int i = 0; i < n; ++i)
                  {
                    double row = 0;
                    for (unsigned int j = 0; j < n; ++j)
                      {
                        row += cell_mass (i, j);
                        cell_mass (i, j) = 0;
                      }
                    cell_mass (i, i) = row;
                  }
              cell->get_dof_indices (dofs);
              constraints.distribute_local_to_global (cell_mass, dofs, mass);
              constraints.distribute_local_to_global (cell_stiffness,
                                                      dofs,
                                                      stiffness);
              constraints.distribute_local_to_global (cell_weights,
                                                      dofs,
                                                      weights);
              constraints.distribute_local_to_global (cell_source,
                                                      dofs,
                                                      source);
            }
        mass.compress (VectorOperation::add);
        stiffness.compress (VectorOperation::add);
        source.compress (VectorOperation::add);
        weights.compress (VectorOperation::add);
        integral = Utilities::MPI::sum (integral, communicator);
        source *= chemo.source_rate / integral;
      }

      // The clump's source density before normalisation: 1 inside, a
      // cosine taper of width w across r = a, 0 outside (compact support,
      // continuous first derivative).
      double
      source_profile (const double r) const
      {
        const double inner = chemo.source_radius - 0.5 * smoothing;
        if (r <= inner)
          return 1;
        if (r >= inner + smoothing)
          return 0;
        return 0.5 * (1 + std::cos (M_PI * (r - inner) / smoothing));
      }

      // Outside the source's support (r > R) the steady state on the
      // unbounded plane is A K0(r/ℓ), A = (1/D) ∫ s(r') I0(r'/ℓ) r' dr' for
      // the normalised density s (∫ s dA = Q). Midpoint rule, converged.
      // Returned scaled, A e^(−R/ℓ), with I0 scaled too, so that a decay
      // length short against the source does not overflow: the field is
      // then A e^(−R/ℓ) · K0(r/ℓ) e^(r/ℓ) · e^((R − r)/ℓ).
      double
      scaled_far_field_amplitude () const
      {
        const double l      = chemo.decay_length ();
        const double R      = chemo.source_radius + 0.5 * smoothing;
        const int    n      = 200000;
        double       moment = 0, mass = 0;
        for (int k = 0; k < n; ++k)
          {
            const double r = (k + 0.5) * R / n;
            moment += source_profile (r) * bessel_i_scaled (0, r / l) *
                      std::exp ((r - R) / l) * r;
            mass += source_profile (r) * r;
          }
        // s = Q / (2π mass dr) × profile
        return chemo.source_rate / (2 * M_PI * chemo.diffusion) * moment / mass;
      }

      // system = α M + β K, rebuilt (with its preconditioner) only when
      // α or β change, that is when dt or the scheme does.
      void
      prepare_system (const double alpha, const double beta)
      {
        if (alpha == assembled_alpha && beta == assembled_beta)
          return;
        system.copy_from (mass);
        system *= alpha;
        system.add (beta, stiffness);
        assembled_alpha = alpha;
        assembled_beta  = beta;
        if (amg)
          preconditioner_amg =
            std::make_unique<PETScWrappers::PreconditionBoomerAMG> (system);
        else
          preconditioner_jacobi =
            std::make_unique<PETScWrappers::PreconditionJacobi> (system);
      }

      void
      solve (const PETScWrappers::MPI::Vector &rhs)
      {
        // CG starts from the linear extrapolation 2 cⁿ − cⁿ⁻¹ of the last
        // two steps, closer to cⁿ⁺¹ than cⁿ is while the field evolves
        // smoothly; previous becomes cⁿ.
        auto &current = scratch[3];
        current       = solution;
        solution *= 2.0;
        solution.add (-1.0, previous);
        previous = current;
        // PETSc's CG tests the preconditioned residual ‖B r‖, so the
        // tolerance is relative to ‖B rhs‖: relative to ‖rhs‖ it would be
        // off by the scale of B (1e-11 for Jacobi at dt = 1e8, where CG
        // then stopped at a tenth of the right answer).
        auto &preconditioned = scratch[0];
        if (amg)
          preconditioner_amg->vmult (preconditioned, rhs);
        else
          preconditioner_jacobi->vmult (preconditioned, rhs);
        SolverControl           control (10000,
                               tolerance * preconditioned.l2_norm () + 1e-300);
        PETScWrappers::SolverCG cg (control, communicator);
        try
          {
            if (amg)
              cg.solve (system, solution, rhs, *preconditioner_amg);
            else
              cg.solve (system, solution, rhs, *preconditioner_jacobi);
          }
        catch (const SolverControl::NoConvergence &e)
          {
            // Not a bug of cello's but a field that cannot be computed: the
            // run stops, saying where and what to look at.
            std::ostringstream message;
            message << "the field step from t = " << step_start
                    << " s: CG did not converge";
            // PETSc reports no step count when it stops on a nan.
            if (e.last_step != numbers::invalid_unsigned_int)
              message << " in " << e.last_step << " iterations";
            message << " (residual " << e.last_residual
                    << "); a residual of nan or inf means the field's values "
                       "overflow: check Field/Source rate, Diffusion "
                       "coefficient and Decay rate";
            throw RunError (message.str ());
          }
        iterations = control.last_step ();
        total_iterations += iterations;
        constraints.distribute (solution);
      }

      // (M + θ dt (D K + λ M)) c⁺ = (M − (1−θ) dt (D K + λ M)) c + dt f
      void
      theta_step (const double dt, const double theta)
      {
        prepare_system (1 + theta * dt * chemo.decay,
                        theta * dt * chemo.diffusion);
        auto &rhs = scratch[1], &tmp = scratch[2];
        mass.vmult (rhs, solution);
        rhs *= 1 - (1 - theta) * dt * chemo.decay;
        if (theta < 1)
          {
            stiffness.vmult (tmp, solution);
            rhs.add (-(1 - theta) * dt * chemo.diffusion, tmp);
          }
        rhs.add (dt, source);
        if (secreting)
          rhs.add (dt, secretion);
        solve (rhs);
      }

      // (3/2 M + dt (D K + λ M)) c⁺ = M (2 c − c⁻/2) + dt f
      void
      bdf2_step (const double dt)
      {
        prepare_system (1.5 + dt * chemo.decay, dt * chemo.diffusion);
        auto &combination = scratch[2], &rhs = scratch[1];
        combination = solution;
        combination *= 2.0;
        combination.add (-0.5, previous);
        mass.vmult (rhs, combination);
        rhs.add (dt, source);
        if (secreting)
          rhs.add (dt, secretion);
        solve (rhs);
      }

      // The heat kernel with decay, from the Gaussian of width σ0:
      // M / (4π D (t + t0)) exp(−r² / (4 D (t + t0)) − λ t), t0 = σ0²/(2D).
      double
      gaussian_kernel (const Point<dim> &x, const double t) const
      {
        const double t0 = initial_width * initial_width / (2 * chemo.diffusion);
        const double s  = 4 * chemo.diffusion * (t + t0);
        return initial_amount / (M_PI * s) *
               std::exp (-x.norm_square () / s - chemo.decay * t);
      }

      double
      l2_error_vs_gaussian () const
      {
        const QGauss<dim>   quadrature (degree + 2);
        FEValues<dim>       fe_values (*mapping,
                                 *fe,
                                 quadrature,
                                 update_values | update_JxW_values |
                                   update_quadrature_points);
        std::vector<double> c (quadrature.size ());
        double              error = 0, norm = 0;
        for (const auto &cell : dof_handler->active_cell_iterators ())
          if (cell->is_locally_owned ())
            {
              fe_values.reinit (cell);
              fe_values.get_function_values (ghosted, c);
              for (unsigned int q = 0; q < quadrature.size (); ++q)
                {
                  const double e =
                    gaussian_kernel (fe_values.quadrature_point (q),
                                     current_time);
                  error += (c[q] - e) * (c[q] - e) * fe_values.JxW (q);
                  norm += e * e * fe_values.JxW (q);
                }
            }
        error = Utilities::MPI::sum (error, communicator);
        norm  = Utilities::MPI::sum (norm, communicator);
        return std::sqrt (error / norm);
      }

      // (∫ c²)^½ by quadrature: cᵀ M c with the condensed M would count
      // the diagonal that constrained rows keep.
      double
      l2_norm () const
      {
        const QGauss<dim>   quadrature (degree + 2);
        FEValues<dim>       fe_values (*mapping,
                                 *fe,
                                 quadrature,
                                 update_values | update_JxW_values);
        std::vector<double> c (quadrature.size ());
        double              norm = 0;
        for (const auto &cell : dof_handler->active_cell_iterators ())
          if (cell->is_locally_owned ())
            {
              fe_values.reinit (cell);
              fe_values.get_function_values (ghosted, c);
              for (unsigned int q = 0; q < quadrature.size (); ++q)
                norm += c[q] * c[q] * fe_values.JxW (q);
            }
        return std::sqrt (Utilities::MPI::sum (norm, communicator));
      }

      // ∫ c = Σ c_i ∫ φ_i, with the weights ∫ φ_i condensed onto the
      // unconstrained DoFs (exact with hanging nodes and c = 0 boundaries,
      // where the constrained entries of c are what the constraints say).
      double
      total_amount () const
      {
        return weights * solution;
      }

      // The exact steady field at every quadrature point of the annulus
      // (0 elsewhere), computed once: the points do not move.
      void
      tabulate_reference ()
      {
        const double        A = scaled_far_field_amplitude ();
        const BesselK0Table k0 (25);
        const double        l = chemo.decay_length ();
        // The support's edge: A K0(r/ℓ) = A k0s(r/ℓ) e^((R0 − r)/ℓ) below.
        const double      R0 = chemo.source_radius + 0.5 * smoothing;
        const QGauss<dim> quadrature (degree + 2);
        FEValues<dim>     fe_values (*mapping,
                                 *fe,
                                 quadrature,
                                 update_quadrature_points);
        reference.clear ();
        if (domain.shape == SubstrateDomain::Shape::mesh_file)
          return; // no exact steady state to compare with
        // A K0(d/ℓ) for the source's amplitude, at distance d ≥ R0.
        const auto far = [&] (const double d, const double k0_scaled) {
          return A * k0_scaled * std::exp ((R0 - d) / l);
        };
        // In the disc, radially symmetric: A K0(r/ℓ) + B I0(r/ℓ), with
        // c'(R) = 0 (B = A K1/I1) or c(R) = 0 (B = −A K0/I0), the ratios
        // scaled: B I0(ρ) = A e^(R0/ℓ) (Ks/Is)(R) i0s(ρ) e^(ρ − 2R).
        const double R = domain.half_width / l;
        const double ratio =
          zero_value ? -bessel_k_scaled (0, R) / bessel_i_scaled (0, R)
                     : bessel_k_scaled (1, R) / bessel_i_scaled (1, R);
        const auto exact = [&] (const Point<dim> &x, const double r) {
          if (domain.shape == SubstrateDomain::Shape::disc)
            return far (r, bessel_k_scaled (0, r / l)) +
                   A * ratio * bessel_i_scaled (0, r / l) *
                     std::exp (R0 / l + r / l - 2 * R);
          // In the square, the source and its images in the walls: at
          // (2 L i, 2 L j), of sign 1 for zero flux and (−1)^(i+j) for zero
          // value; |i|, |j| <= 3 leaves out terms below K0(6 L / ℓ).
          double e = far (r, bessel_k_scaled (0, r / l));
          for (int i = -3; i <= 3; ++i)
            for (int j = -3; j <= 3; ++j)
              {
                const double sign = zero_value && (i + j) % 2 != 0 ? -1 : 1;
                const double d = std::hypot (x[0] - 2 * domain.half_width * i,
                                             x[1] - 2 * domain.half_width * j);
                // K0(25) / K0(1) < 1e-11: farther images vanish.
                if ((i != 0 || j != 0) && d < 25 * l)
                  e += sign * far (d, k0.scaled (d / l));
              }
          return e;
        };
        for (const auto &cell : dof_handler->active_cell_iterators ())
          if (cell->is_locally_owned ())
            {
              fe_values.reinit (cell);
              for (unsigned int q = 0; q < quadrature.size (); ++q)
                {
                  const Point<dim> x = fe_values.quadrature_point (q);
                  const double     r = x.norm ();
                  reference.push_back (
                    r >= annulus[0] && r <= annulus[1]
                      ? exact (x, r)
                      : std::numeric_limits<double>::quiet_NaN ());
                }
            }
      }

      double
      l2_error_vs_steady () const
      {
        const QGauss<dim>   quadrature (degree + 2);
        FEValues<dim>       fe_values (*mapping,
                                 *fe,
                                 quadrature,
                                 update_values | update_JxW_values);
        std::vector<double> c (quadrature.size ());
        double              error = 0, norm = 0;
        std::size_t         k = 0;
        for (const auto &cell : dof_handler->active_cell_iterators ())
          if (cell->is_locally_owned ())
            {
              fe_values.reinit (cell);
              fe_values.get_function_values (ghosted, c);
              for (unsigned int q = 0; q < quadrature.size (); ++q, ++k)
                {
                  const double e = reference[k];
                  if (std::isnan (e))
                    continue;
                  error += (c[q] - e) * (c[q] - e) * fe_values.JxW (q);
                  norm += e * e * fe_values.JxW (q);
                }
            }
        error = Utilities::MPI::sum (error, communicator);
        norm  = Utilities::MPI::sum (norm, communicator);
        return norm > 0 ? std::sqrt (error / norm) : 0;
      }

      // First, so that MPI and PETSc run before any PETSc member exists.
      const bool                mpi_ready = (ensure_mpi (), true);
      const SubstrateDomain     domain;
      const unsigned int        degree;
      const bool                crank_nicolson, bdf2, gaussian;
      const double              initial_amount, initial_width;
      const bool                box, lumped;
      const bool                zero_value;
      const std::vector<double> zero_value_ids;
      const bool                amg;
      const double              tolerance;
      const std::vector<double> annulus;
      const bool                rannacher;
      const double              secretion_smoothing;
      const ParameterValues     section;
      double                    smoothing = 0;
      Chemoattractant           chemo;

      MPI_Comm                                                   communicator;
      std::unique_ptr<parallel::distributed::Triangulation<dim>> triangulation;
      std::unique_ptr<FE_Q<dim>>                                 fe;
      std::unique_ptr<DoFHandler<dim>>                           dof_handler;
      std::unique_ptr<Mapping<dim>>                              mapping;
      std::unique_ptr<FEPointEvaluation<1, dim>> point_evaluation;
      // Scratch of values_and_gradients(), kept to avoid allocating.
      std::vector<double> evaluation, local;
      /// Scratch of share_evaluations().
      std::vector<int>    shared_index, all_index, counts, offsets;
      std::vector<double> shared_values, all_values;
      std::vector<types::global_dof_index> dofs;
      // The direct lookup on the uniform square (see build_lookup()).
      std::vector<char>                    lookup_owned;
      std::vector<unsigned int>            lookup_dofs;
      std::vector<double>                  relevant_values;
      std::vector<types::global_dof_index> relevant_indices;
      unsigned int                         lookup_n = 0;
      double                               lookup_h = 0;
      IndexSet                             owned, relevant;
      AffineConstraints<double>            constraints;
      PETScWrappers::MPI::SparseMatrix     mass, stiffness, system;
      PETScWrappers::MPI::Vector           solution, ghosted, source, weights;
      PETScWrappers::MPI::Vector           secretion; ///< the cells' sources
      /// Work vectors of a step, made once: creating PETSc vectors every
      /// step cost page faults and a tenth of a small field's step time.
      std::array<PETScWrappers::MPI::Vector, 4> scratch;
      bool                                      secreting = false;
      double secretion_rate                               = 0; ///< amount/s
      std::unique_ptr<PETScWrappers::PreconditionJacobi> preconditioner_jacobi;
      std::unique_ptr<PETScWrappers::PreconditionBoomerAMG> preconditioner_amg;
      std::unique_ptr<GridTools::Cache<dim>>                cache;
      /// Scratch of locate().
      std::vector<
        std::pair<BoundingBox<dim>, Triangulation<dim>::active_cell_iterator>>
                                 candidates;
      std::vector<double>        reference;
      PETScWrappers::MPI::Vector previous;
      double                     assembled_alpha = -1, assembled_beta = -1;
      double                     previous_dt = -1, current_time = 0;
      unsigned long              steps   = 0;
      unsigned long              outside = 0;
      unsigned int  iterations       = 0; ///< CG iterations of the last solve
      unsigned long total_iterations = 0; ///< of all solves
      double        step_start       = 0; ///< of the field step under way, s
    };
  } // namespace

  CELLO_REGISTER_FIELD (Diffusion,
                        "diffusion",
                        "Field/Diffusion",
                        "finite elements (deal.II) for D Δc − λ c + s on the "
                        "substrate")
} // namespace cello
