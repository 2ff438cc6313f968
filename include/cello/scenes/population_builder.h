// The Cells section: which surface mesh the cells are made of, how many,
// where they are put, and their node masses.
#ifndef CELLO_SCENES_POPULATION_BUILDER_H
#define CELLO_SCENES_POPULATION_BUILDER_H

#include <cello/base/parameter_schema.h>
#include <cello/base/parameter_values.h>
#include <cello/cells/population.h>

#include <string>

namespace cello
{
  void
  declare_population_parameters (SectionSpec &section);

  /**
   * Builds the population from the resolved Cells section (a mesh file is
   * looked up relative to the parameter file that names it). Throws
   * InputError naming the entry when a mesh cannot be made or read.
   */
  /**
   * The rest shape of the cells (Cells/Mesh: generated or read, relative
   * to the parameter file that names it). Throws InputError naming the
   * entry when it cannot be made or read.
   */
  SurfaceMesh
  make_cell_shape (const ParameterValues &section);

  /// How many cells the Cells section asks for, the clump included.
  unsigned long
  requested_cells (const ParameterValues &section);

  /**
   * Which of the cells a build makes: those whose index (their id) lies in
   * part @p part of @p parts equal, consecutive blocks. Every cell is
   * placed and checked for overlaps whatever the block, so that a block
   * holds exactly the cells a whole build would hold with those ids.
   */
  struct CellBlock
  {
    unsigned long part  = 0;
    unsigned long parts = 1;
  };

  Population
  build_population (const ParameterValues &section,
                    SurfaceMesh            shape,
                    unsigned long          random_seed,
                    const Vec3            &clump_centre,
                    const CellBlock       &block = {});
} // namespace cello

#endif
