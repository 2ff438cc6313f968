// All cell objects of a scene, as structure-of-arrays state: node arrays
// are contiguous over the whole population, cells are ranges of nodes.
#ifndef CELLO_CELLS_POPULATION_H
#define CELLO_CELLS_POPULATION_H

#include <cello/geometry/surface_mesh.h>
#include <cello/geometry/vec.h>

#include <string>
#include <vector>

namespace cello
{
  /**
   * @brief The cells of a scene and their node state.
   *
   * Cell c owns nodes [first_node[c], first_node[c+1]); its facets are
   * those of shapes[shape[c]] offset by first_node[c]. Shapes are shared
   * by all cells made from the same mesh. Node arrays never change size
   * during a run, so the time step allocates nothing.
   */
  class Population
  {
  public:
    /// Registers a rest shape (a validated mesh); returns its index.
    unsigned int
    add_shape (SurfaceMesh shape);

    /**
     * Adds a cell of shape @p shape_index whose nodes are the shape's
     * vertices translated by @p offset, at rest, with @p node_mass each.
     */
    unsigned int
    add_cell (unsigned int shape_index,
              const Vec3  &offset,
              unsigned int cell_type,
              double       node_mass);

    unsigned int
    n_cells () const
    {
      return static_cast<unsigned int> (shape.size ());
    }
    unsigned int
    n_nodes () const
    {
      return static_cast<unsigned int> (positions.size ());
    }
    unsigned int
    n_facets () const;

    /// The index of the cell type called @p name, or −1.
    int
    type_index (const std::string &name) const;
    /// The index of the type 'clump' (Cells/Clump cells > 0), or −1.
    int
    clump_type () const
    {
      return type_index ("clump");
    }

    /// The sorting group of cell @p c (−1 for the clump).
    int
    group_of_cell (const unsigned int c) const
    {
      return type_group.empty () ? int (type[c]) : type_group[type[c]];
    }

    const std::vector<Facet> &
    facets_of (unsigned int cell) const
    {
      return shapes[shape[cell]].facets;
    }

    double
    volume (unsigned int cell) const;
    Vec3
    centroid (unsigned int cell) const;

    // Per node.
    std::vector<Vec3>   positions;  ///< µm
    std::vector<Vec3>   velocities; ///< µm/s
    std::vector<Vec3>   forces;     ///< pN, rebuilt every step
    std::vector<double> masses;     ///< pN·s²/µm
    /// Weight of each node in the constraint projections: 1/m, or 0 for
    /// a fixed node (set by the fixed-nodes effect).
    std::vector<double> mobility;
    /// A unit direction in which a contact constraint (the substrate)
    /// holds the node during this step's constraint passes, or zero. The
    /// other projections move the node only perpendicular to it, so that
    /// coupled constraints do not undo each other. Cleared by the time
    /// loop before each step's constraint passes.
    std::vector<Vec3> held_direction;

    // Per cell.
    std::vector<unsigned int> first_node{0}; ///< n_cells() + 1 offsets
    std::vector<unsigned int> shape;
    std::vector<unsigned int> type;
    /**
     * The cell's identity over the whole run and all MPI ranks (CellId):
     * its index in the population the scene built. With cells distributed
     * over ranks (scenes/cell_distribution.h) a rank holds some of them,
     * always in increasing id, so that every loop over cells or pairs
     * visits them in the order one rank does. Anything a cell is named by
     * beyond this rank (random streams, messages) uses the id.
     */
    std::vector<unsigned int> id;
    /// 1 for the cells this rank owns and steps, 0 for ghost copies of
    /// other ranks' cells (positions refreshed every step, results
    /// discarded); per cell and per node. All 1 on one rank.
    std::vector<unsigned char> owned, node_owned;
    /// The aggregate a cell belongs to (the lowest index of its cells), or
    /// −1; kept by the adhesion effect, empty without it.
    std::vector<int> aggregate;

    std::vector<SurfaceMesh> shapes;
    std::vector<std::string> type_names;
    /**
     * Per type, the sorting group it belongs to (Cells/Type groups: twins
     * such as A and A2 of a 2:1 scene sort as one), or −1 for the clump,
     * which sorting measures leave out. Groups are named by their first
     * type (group_names).
     */
    std::vector<int>         type_group;
    std::vector<std::string> group_names;

    /// Scene/Random seed: every random stream of the run derives from it.
    unsigned long random_seed = 0;

    /// The largest bounding-box diagonal of a cell as built, µm, over all
    /// the cells the scene placed (also those a rank did not build); 0
    /// when the population was not made by the builder.
    double largest_cell_size = 0;

    /// How many cells the scene placed, over all ranks (a rank built in
    /// blocks holds only some: Population::id runs up to this); 0 when
    /// the population was not made by the builder (then it is n_cells()).
    unsigned int cells_in_scene = 0;
  };
} // namespace cello

#endif
