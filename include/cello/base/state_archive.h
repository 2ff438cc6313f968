// The state of a run as named arrays, what a checkpoint holds: each part
// of the run (the population, an effect, the field, the time loop) puts
// its arrays under its own prefix ("effects/adhesion/links") and reads
// them back on restart. The archive knows nothing of files: the HDF5
// writer (output/checkpoint.h) stores each entry as a dataset at its
// path, which keeps HDF5 out of the cell module.
#ifndef CELLO_BASE_STATE_ARCHIVE_H
#define CELLO_BASE_STATE_ARCHIVE_H

#include <cello/base/exceptions.h>
#include <cello/geometry/vec.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace cello
{
  class StateArchive
  {
  public:
    void
    put (const std::string &key, std::vector<double> values)
    {
      reals[key] = std::move (values);
    }
    void
    put (const std::string &key, std::vector<std::uint64_t> values)
    {
      integers[key] = std::move (values);
    }
    void
    put (const std::string &key, std::string text)
    {
      texts[key] = std::move (text);
    }
    void
    put (const std::string &key, const std::vector<Vec3> &vectors)
    {
      put (key, flatten (vectors));
    }
    void
    put_scalar (const std::string &key, const double value)
    {
      put (key, std::vector<double>{value});
    }
    void
    put_count (const std::string &key, const std::uint64_t value)
    {
      put (key, std::vector<std::uint64_t>{value});
    }

    /// The entries, each a RunError naming the key if it is missing (a
    /// checkpoint of an older cello, or of a scene without that part).
    const std::vector<double> &
    get_reals (const std::string &key) const
    {
      return find (reals, key);
    }
    const std::vector<std::uint64_t> &
    get_integers (const std::string &key) const
    {
      return find (integers, key);
    }
    const std::string &
    get_text (const std::string &key) const
    {
      return find (texts, key);
    }
    /// @p n vectors; a RunError if the entry does not hold exactly them.
    std::vector<Vec3>
    get_vectors (const std::string &key, const std::size_t n) const
    {
      const auto &flat = get_reals (key);
      if (flat.size () != 3 * n)
        throw RunError ("checkpoint entry '" + key + "' holds " +
                        std::to_string (flat.size () / 3) + " vectors, not " +
                        std::to_string (n));
      std::vector<Vec3> v (n);
      for (std::size_t i = 0; i < n; ++i)
        v[i] = Vec3 (flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
      return v;
    }
    double
    get_scalar (const std::string &key) const
    {
      return single (get_reals (key), key);
    }
    std::uint64_t
    get_count (const std::string &key) const
    {
      return single (get_integers (key), key);
    }
    bool
    has (const std::string &key) const
    {
      return reals.count (key) || integers.count (key) || texts.count (key);
    }

    std::map<std::string, std::vector<double>>        reals;
    std::map<std::string, std::vector<std::uint64_t>> integers;
    std::map<std::string, std::string>                texts;

  private:
    template <typename Map>
    static const typename Map::mapped_type &
    find (const Map &map, const std::string &key)
    {
      const auto it = map.find (key);
      if (it == map.end ())
        throw RunError ("the checkpoint has no entry '" + key +
                        "' (written by another version of cello, or by a "
                        "scene without that part)");
      return it->second;
    }
    template <typename T>
    static T
    single (const std::vector<T> &v, const std::string &key)
    {
      if (v.size () != 1)
        throw RunError ("checkpoint entry '" + key + "' is not one value");
      return v[0];
    }
  };
} // namespace cello

#endif
