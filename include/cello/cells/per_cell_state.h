// What a part of the run keeps per cell (an effect's running maxima, a
// cell's random stream and direction, next a cell's internal variables),
// declared once: each array is named, says whether a checkpoint holds it
// and what a dividing cell's daughters get of it, and everything that
// follows the cells comes from that declaration: saving to and loading
// from a checkpoint (with the size checked), packing a cell's record for
// another MPI rank and unpacking it, resizing to a new population, a cell
// dividing in two and a cell removed.
//
// The arrays stay the owner's own std::vectors, indexed by cell: the
// declaration holds references to them, so the owner declares them in its
// constructor and is neither copied nor moved afterwards.
#ifndef CELLO_CELLS_PER_CELL_STATE_H
#define CELLO_CELLS_PER_CELL_STATE_H

#include <cello/base/byte_buffer.h>
#include <cello/base/exceptions.h>
#include <cello/base/replayed_stream.h>
#include <cello/base/state_archive.h>
#include <cello/cells/population.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace cello
{
  /// What the two daughters of a dividing cell get of a per-cell value.
  enum class OnDivision
  {
    copy,  ///< both the mother's value (a direction, a running maximum)
    split, ///< shared in the daughters' volume fractions (an amount)
    /// the mother keeps it, the daughter starts anew: a total over the
    /// cells (a count of events, a random stream's place) is unchanged
    kept_by_mother,
    reset ///< both the value a new cell starts with (a phase's timer)
  };

  /// Whether a checkpoint holds the array, or the scene rebuilds it on a
  /// restart (initialize() from the scene, or the next step).
  enum class Checkpointed
  {
    yes,
    no
  };

  /**
   * How one cell's value is stored in a checkpoint: @p width numbers of
   * type Number (double or std::uint64_t), the cells one after the other
   * in one entry. Specialise it for a struct of one kind of number.
   */
  template <typename T, typename Enable = void>
  struct CellValueLayout;

  template <>
  struct CellValueLayout<double>
  {
    using Number                        = double;
    static constexpr unsigned int width = 1;
    static void
    write (const double &value, Number *out)
    {
      out[0] = value;
    }
    static double
    read (const Number *in)
    {
      return in[0];
    }
  };

  template <>
  struct CellValueLayout<Vec3>
  {
    using Number                        = double;
    static constexpr unsigned int width = 3;
    static void
    write (const Vec3 &value, Number *out)
    {
      for (int d = 0; d < 3; ++d)
        out[d] = value[d];
    }
    static Vec3
    read (const Number *in)
    {
      return Vec3 (in[0], in[1], in[2]);
    }
  };

  template <typename T>
  struct CellValueLayout<
    T,
    std::enable_if_t<std::is_integral_v<T> && std::is_unsigned_v<T>>>
  {
    using Number                        = std::uint64_t;
    static constexpr unsigned int width = 1;
    static void
    write (const T &value, Number *out)
    {
      out[0] = value;
    }
    static T
    read (const Number *in)
    {
      return static_cast<T> (in[0]);
    }
  };


  /// The value a new cell starts with unless a declaration names one:
  /// zero (Eigen's vectors are not zeroed by their default constructor).
  template <typename T>
  T
  zero_value ()
  {
    if constexpr (std::is_same_v<T, Vec3>)
      return Vec3::Zero ();
    else
      return T{};
  }


  class PerCellState
  {
  public:
    PerCellState ()                     = default;
    PerCellState (const PerCellState &) = delete;
    PerCellState &
    operator= (const PerCellState &) = delete;

    /**
     * Declares @p values, one per cell, under @p name (the checkpoint
     * entry is PREFIX + name). A new cell (a resize, a reset at a
     * division) starts with @p initial. Splitting needs a value that
     * scales (double or Vec3).
     */
    template <typename T>
    void
    declare (std::vector<T>    &values,
             const std::string &name,
             const OnDivision   rule,
             const Checkpointed saved   = Checkpointed::yes,
             const T           &initial = zero_value<T> ())
    {
      if constexpr (!std::is_same_v<T, double> && !std::is_same_v<T, Vec3>)
        if (rule == OnDivision::split)
          throw std::logic_error ("per-cell array '" + name +
                                  "' cannot be split at a division: only "
                                  "real values and vectors scale");
      check_new (name);
      columns.push_back (
        std::make_unique<Array<T>> (values, name, rule, saved, initial));
    }

    /**
     * Declares one random stream per cell, stream @p stream of the seed
     * sequence (Population::random_seed, stream, cell id), kept as the
     * count of numbers it has given: the same on whichever rank holds the
     * cell. A daughter of a division has the stream of her own id, from
     * its start.
     */
    void
    declare_streams (std::vector<ReplayedStream> &streams,
                     const std::string           &name,
                     const std::uint64_t          stream)
    {
      check_new (name);
      columns.push_back (std::make_unique<Streams> (streams, name, stream));
    }

    /// The checkpointed arrays into @p archive, under @p prefix.
    void
    save (const std::string &prefix, StateArchive &archive) const
    {
      for (const auto &column : columns)
        if (column->saved == Checkpointed::yes)
          column->save (prefix + column->name, archive);
    }

    /// The checkpointed arrays from @p archive, each checked to hold one
    /// value per cell of @p p (a RunError naming the entry otherwise);
    /// the others are resized to it.
    void
    load (const std::string  &prefix,
          const StateArchive &archive,
          const Population   &p)
    {
      for (const auto &column : columns)
        if (column->saved == Checkpointed::yes)
          column->load (prefix + column->name, archive, p);
        else
          column->resize (p.n_cells ());
    }

    /// Cell @p c's values, in the order of declaration.
    void
    pack (const unsigned int c, ByteWriter &out) const
    {
      for (const auto &column : columns)
        column->pack (c, out);
    }

    /// Every array sized to @p n cells, before unpack() or load() fills
    /// them: a new cell's values start at their initial value, its random
    /// stream unnamed until unpack() or load() names it by the cell's id
    /// (a daughter's comes from divide()).
    void
    resize (const std::size_t n)
    {
      for (const auto &column : columns)
        column->resize (n);
    }

    /// Cell @p c of the new population @p p, from its record.
    void
    unpack (const Population &p, const unsigned int c, ByteReader &in)
    {
      for (const auto &column : columns)
        column->unpack (p, c, in);
    }

    /**
     * Cell @p mother divides: a daughter is inserted at @p daughter (an
     * index of @p p, the population with her in it; a mother at or after
     * it has moved up by one), and each array gives the two what its rule
     * says, the mother keeping @p fraction of a split value and the
     * daughter 1 − fraction.
     */
    void
    divide (const Population  &p,
            const unsigned int mother,
            const unsigned int daughter,
            const double       fraction)
    {
      if (!(fraction >= 0 && fraction <= 1))
        throw std::logic_error ("a division's volume fraction must lie in "
                                "[0, 1]");
      for (const auto &column : columns)
        column->divide (p, mother, daughter, fraction);
    }

    /// Cell @p c removed; the cells after it move down by one.
    void
    remove (const unsigned int c)
    {
      for (const auto &column : columns)
        column->remove (c);
    }

  private:
    struct Column
    {
      Column (const std::string &name,
              const OnDivision   rule,
              const Checkpointed saved)
        : name (name)
        , rule (rule)
        , saved (saved)
      {}
      virtual ~Column () = default;
      virtual void
      save (const std::string &key, StateArchive &) const = 0;
      virtual void
      load (const std::string &key,
            const StateArchive &,
            const Population &) = 0;
      virtual void
      pack (unsigned int c, ByteWriter &) const = 0;
      virtual void
      resize (std::size_t n) = 0;
      virtual void
      unpack (const Population &, unsigned int c, ByteReader &) = 0;
      virtual void
      divide (const Population &,
              unsigned int mother,
              unsigned int daughter,
              double       fraction) = 0;
      virtual void
      remove (unsigned int c) = 0;

      const std::string  name;
      const OnDivision   rule;
      const Checkpointed saved;
    };

    // The mother's index once a daughter is inserted at @p daughter.
    static unsigned int
    moved_mother (const unsigned int mother, const unsigned int daughter)
    {
      return mother >= daughter ? mother + 1 : mother;
    }

    template <typename T>
    struct Array : Column
    {
      using Layout = CellValueLayout<T>;
      using Number = typename Layout::Number;

      Array (std::vector<T>    &values,
             const std::string &name,
             const OnDivision   rule,
             const Checkpointed saved,
             const T           &initial)
        : Column (name, rule, saved)
        , values (values)
        , initial (initial)
      {}

      void
      save (const std::string &key, StateArchive &archive) const override
      {
        std::vector<Number> numbers (Layout::width * values.size ());
        for (std::size_t c = 0; c < values.size (); ++c)
          Layout::write (values[c], numbers.data () + Layout::width * c);
        archive.put (key, std::move (numbers));
      }

      void
      load (const std::string  &key,
            const StateArchive &archive,
            const Population   &p) override
      {
        const std::vector<Number> *numbers;
        if constexpr (std::is_same_v<Number, double>)
          numbers = &archive.get_reals (key);
        else
          numbers = &archive.get_integers (key);
        if (numbers->size () != std::size_t (Layout::width) * p.n_cells ())
          throw RunError ("checkpoint entry '" + key + "' holds " +
                          std::to_string (numbers->size ()) + " numbers, not " +
                          std::to_string (Layout::width) + " for each of the " +
                          std::to_string (p.n_cells ()) + " cells");
        values.resize (p.n_cells ());
        for (std::size_t c = 0; c < values.size (); ++c)
          values[c] = Layout::read (numbers->data () + Layout::width * c);
      }

      void
      pack (const unsigned int c, ByteWriter &out) const override
      {
        out.put (values[c]);
      }

      void
      resize (const std::size_t n) override
      {
        values.resize (n, initial);
      }

      void
      unpack (const Population &, const unsigned int c, ByteReader &in) override
      {
        values[c] = in.template get<T> ();
      }

      void
      divide (const Population &,
              const unsigned int mother,
              const unsigned int daughter,
              const double       fraction) override
      {
        const T value = values[mother];
        values.insert (values.begin () + daughter, initial);
        T &kept  = values[moved_mother (mother, daughter)];
        T &given = values[daughter];
        switch (rule)
          {
            case OnDivision::copy:
              kept = given = value;
              break;
            case OnDivision::split:
              if constexpr (std::is_same_v<T, double> ||
                            std::is_same_v<T, Vec3>)
                {
                  kept  = fraction * value;
                  given = (1 - fraction) * value;
                }
              break;
            case OnDivision::kept_by_mother:
              kept  = value;
              given = initial;
              break;
            case OnDivision::reset:
              kept = given = initial;
              break;
          }
      }

      void
      remove (const unsigned int c) override
      {
        values.erase (values.begin () + c);
      }

      std::vector<T> &values;
      const T         initial;
    };

    struct Streams : Column
    {
      Streams (std::vector<ReplayedStream> &streams,
               const std::string           &name,
               const std::uint64_t          stream)
        : Column (name, OnDivision::kept_by_mother, Checkpointed::yes)
        , streams (streams)
        , stream (stream)
      {}

      ReplayedStream
      of (const Population   &p,
          const unsigned int  c,
          const std::uint64_t n) const
      {
        return ReplayedStream (p.random_seed, stream, p.id[c], n);
      }

      void
      save (const std::string &key, StateArchive &archive) const override
      {
        std::vector<std::uint64_t> counts;
        counts.reserve (streams.size ());
        for (const ReplayedStream &s : streams)
          counts.push_back (s.count ());
        archive.put (key, std::move (counts));
      }

      void
      load (const std::string  &key,
            const StateArchive &archive,
            const Population   &p) override
      {
        const auto &counts = archive.get_integers (key);
        if (counts.size () != p.n_cells ())
          throw RunError ("checkpoint entry '" + key + "' holds " +
                          std::to_string (counts.size ()) +
                          " counts, not one for each of the " +
                          std::to_string (p.n_cells ()) + " cells");
        streams.resize (p.n_cells ());
        for (unsigned int c = 0; c < p.n_cells (); ++c)
          streams[c] = of (p, c, counts[c]);
      }

      void
      pack (const unsigned int c, ByteWriter &out) const override
      {
        out.put (streams[c].count ());
      }

      void
      resize (const std::size_t n) override
      {
        streams.resize (n);
      }

      void
      unpack (const Population  &p,
              const unsigned int c,
              ByteReader        &in) override
      {
        streams[c] = of (p, c, in.get<std::uint64_t> ());
      }

      // The mother goes on with her stream; the daughter starts her own.
      void
      divide (const Population &p,
              const unsigned int,
              const unsigned int daughter,
              const double) override
      {
        streams.insert (streams.begin () + daughter, of (p, daughter, 0));
      }

      void
      remove (const unsigned int c) override
      {
        streams.erase (streams.begin () + c);
      }

      std::vector<ReplayedStream> &streams;
      const std::uint64_t          stream;
    };

    void
    check_new (const std::string &name) const
    {
      for (const auto &column : columns)
        if (column->name == name)
          throw std::logic_error ("per-cell array '" + name +
                                  "' declared twice");
    }

    std::vector<std::unique_ptr<Column>> columns;
  };
} // namespace cello

#endif
