// Resolved, validated parameter values of one run, and where each came
// from (file and line, a --set override, or the default). Plugins read
// their section through a view; check() failures name the entry's origin.
#ifndef CELLO_BASE_PARAMETER_VALUES_H
#define CELLO_BASE_PARAMETER_VALUES_H

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace cello
{
  /// Where a value was written: "scene.prm:12", "--set", or "default".
  struct ValueOrigin
  {
    std::string  file;
    unsigned int line = 0;
    /// The folder a relative path in this value is taken from ('/'-ended,
    /// or empty for the working directory): the folder of the file that
    /// sets it, and for a --set the folder of the scene file.
    std::string directory;

    std::string
    describe () const;
  };


  /**
   * @brief A view of the resolved values below one section path.
   *
   * Paths are '/'-separated ("Scene/End time"). Every value was matched
   * against its Pattern before it got here, so the typed getters only
   * convert; asking for an undeclared entry is a programming error.
   */
  class ParameterValues
  {
  public:
    ParameterValues ();

    /// Records a value (used by the parameter reader).
    void
    set (const std::string &path,
         const std::string &value,
         const ValueOrigin &origin);

    /// The view of subsection @p name of this view.
    ParameterValues
    section (const std::string &name) const;

    bool
    has (const std::string &entry) const;

    const std::string &
    get (const std::string &entry) const;
    double
    get_double (const std::string &entry) const;
    long
    get_integer (const std::string &entry) const;
    bool
    get_bool (const std::string &entry) const;
    /// Comma-separated items, trimmed; empty text gives an empty list.
    std::vector<std::string>
    get_list (const std::string &entry) const;
    std::vector<double>
    get_reals (const std::string &entry) const;
    /// Exactly three comma-separated reals.
    std::array<double, 3>
    get_point (const std::string &entry) const;

    const ValueOrigin &
    origin (const std::string &entry) const;

    /**
     * The value of @p entry as a file path: an absolute path as it is; a
     * relative one relative to the directory of the parameter file that
     * set it (relative to the working directory when it came from --set
     * or is the default).
     */
    std::string
    get_path (const std::string &entry) const;

    /// The full path of @p entry in this view.
    std::string
    path (const std::string &entry) const;

    /**
     * An InputError for @p entry: "<origin>: <path> = '<value>': <what>".
     * Used by the check() of each section.
     */
    [[noreturn]] void
    fail (const std::string &entry, const std::string &what) const;

    /// All full paths and values, in path order.
    const std::map<std::string, std::string> &
    all () const;

  private:
    struct Store
    {
      std::map<std::string, std::string> values;
      std::map<std::string, ValueOrigin> origins;
    };
    std::shared_ptr<Store> store;
    std::string            prefix;
  };
} // namespace cello

#endif
