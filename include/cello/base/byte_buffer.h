// A cell's record as bytes, for moving cells between MPI ranks
// (scenes/cell_distribution.h): each part of the run appends what it keeps
// of a cell, and reads it back in the same order on the receiving rank.
// Only trivially copyable values go in; both ends are the same build, so
// no byte order or padding question arises.
#ifndef CELLO_BASE_BYTE_BUFFER_H
#define CELLO_BASE_BYTE_BUFFER_H

#include <cello/geometry/vec.h>

#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace cello
{
  /// What may go into a record: trivially copyable values, and Vec3 (three
  /// doubles without padding, though Eigen declares its own copy).
  template <typename T>
  constexpr bool is_record_value_v =
    std::is_trivially_copyable_v<T> || std::is_same_v<T, Vec3>;
  static_assert (sizeof (Vec3) == 3 * sizeof (double));

  class ByteWriter
  {
  public:
    explicit ByteWriter (std::vector<char> &bytes)
      : bytes (bytes)
    {}

    template <typename T>
    void
    put (const T &value)
    {
      static_assert (is_record_value_v<T>);
      const std::size_t at = bytes.size ();
      bytes.resize (at + sizeof (T));
      std::memcpy (static_cast<void *> (bytes.data () + at),
                   static_cast<const void *> (&value),
                   sizeof (T));
    }

    template <typename T>
    void
    put (const T *values, const std::size_t n)
    {
      static_assert (is_record_value_v<T>);
      const std::size_t at = bytes.size ();
      bytes.resize (at + n * sizeof (T));
      if (n > 0)
        std::memcpy (static_cast<void *> (bytes.data () + at),
                     static_cast<const void *> (values),
                     n * sizeof (T));
    }

    std::size_t
    size () const
    {
      return bytes.size ();
    }

  private:
    std::vector<char> &bytes;
  };


  class ByteReader
  {
  public:
    ByteReader (const char *begin, const char *end)
      : at (begin)
      , end (end)
    {}

    template <typename T>
    T
    get ()
    {
      T value;
      get (&value, 1);
      return value;
    }

    template <typename T>
    void
    get (T *values, const std::size_t n)
    {
      static_assert (is_record_value_v<T>);
      if (at + n * sizeof (T) > end)
        throw std::out_of_range ("cell record read past its end");
      if (n > 0)
        std::memcpy (static_cast<void *> (values),
                     static_cast<const void *> (at),
                     n * sizeof (T));
      at += n * sizeof (T);
    }

    bool
    done () const
    {
      return at == end;
    }

  private:
    const char *at;
    const char *end;
  };
} // namespace cello

#endif
