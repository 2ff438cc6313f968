// The diffusion field's exact references: the Gaussian of a point
// release, the tabulated steady solution, and the errors against them
// (class in diffusion.h).
#include "bessel_k0_table.h"
#include "diffusion.h"

namespace cello
{
  namespace diffusion_field
  {

    // The heat kernel with decay, from the Gaussian of width σ0:
    // M / (4π D (t + t0)) exp(−r² / (4 D (t + t0)) − λ t), t0 = σ0²/(2D).
    double
    Diffusion::gaussian_kernel (const Point<dim> &x, const double t) const
    {
      const double t0 = initial_width * initial_width / (2 * chemo.diffusion);
      const double s  = 4 * chemo.diffusion * (t + t0);
      return initial_amount / (M_PI * s) *
             std::exp (-x.norm_square () / s - chemo.decay * t);
    }


    double
    Diffusion::l2_error_vs_gaussian () const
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
    Diffusion::l2_norm () const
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


    // The exact steady field at every quadrature point of the annulus
    // (0 elsewhere), computed once: the points do not move.
    void
    Diffusion::tabulate_reference ()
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
      const double R     = domain.half_width / l;
      const double ratio = zero_value
                             ? -bessel_k_scaled (0, R) / bessel_i_scaled (0, R)
                             : bessel_k_scaled (1, R) / bessel_i_scaled (1, R);
      const auto   exact = [&] (const Point<dim> &x, const double r) {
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
    Diffusion::l2_error_vs_steady () const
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


  } // namespace diffusion_field
} // namespace cello
