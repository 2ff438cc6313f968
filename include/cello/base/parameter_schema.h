// The declared parameters of a scene, without deal.II: what entries exist,
// their defaults, the values they accept, their units and documentation.
// base/parameter_handler.cc turns this into a dealii::ParameterHandler;
// the cell module declares through it so that it never includes deal.II.
#ifndef CELLO_BASE_PARAMETER_SCHEMA_H
#define CELLO_BASE_PARAMETER_SCHEMA_H

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace cello
{
  /**
   * @brief The values an entry accepts (a plain description of a
   * dealii::Patterns object). Bounds are inclusive.
   */
  struct Pattern
  {
    enum class Kind
    {
      real,
      integer,
      boolean,
      selection,
      multiple_selection,
      real_list,
      text
    };

    Kind                     kind  = Kind::text;
    double                   lower = -std::numeric_limits<double>::max ();
    double                   upper = std::numeric_limits<double>::max ();
    std::vector<std::string> options;
    unsigned int             min_items = 0;
    unsigned int             max_items = std::numeric_limits<int>::max ();

    static Pattern
    real (double lower = -std::numeric_limits<double>::max (),
          double upper = std::numeric_limits<double>::max ());
    static Pattern
    integer (long lower = std::numeric_limits<int>::min (),
             long upper = std::numeric_limits<int>::max ());
    static Pattern
    boolean ();
    static Pattern
    selection (std::vector<std::string> options);
    static Pattern
    multiple_selection (std::vector<std::string> options);
    /// A comma-separated list of reals, each in [lower, upper].
    static Pattern
    real_list (unsigned int min_items,
               unsigned int max_items,
               double       lower = -std::numeric_limits<double>::max (),
               double       upper = std::numeric_limits<double>::max ());
    static Pattern
    text ();

    /// What a user may write, in words: "a real number in [0, inf)".
    std::string
    description () const;
  };


  /// One declared entry.
  struct EntrySpec
  {
    std::string name;
    std::string default_value;
    Pattern     pattern;
    std::string unit; ///< "µm", "pN·s/µm", or "" for dimensionless
    std::string documentation;
  };


  /**
   * @brief A section of the parameter tree: entries and subsections, in
   * declaration order. Subsection references stay valid as more are added.
   */
  class SectionSpec
  {
  public:
    explicit SectionSpec (std::string name = "");

    /// The subsection @p name, created empty if it does not exist yet.
    SectionSpec &
    enter (const std::string &name);

    /// Like enter(), for a '/'-separated path of subsections.
    SectionSpec &
    enter_path (const std::string &path);

    /// Declares an entry; declaring the same name twice is a bug.
    void
    declare (const std::string &name,
             const std::string &default_value,
             const Pattern     &pattern,
             const std::string &unit,
             const std::string &documentation);

    /// A paragraph on the section as a whole (what it is, which plugins
    /// it chooses between), for the reference page; appended to what is
    /// there.
    void
    describe (const std::string &text);
    const std::string &
    description () const
    {
      return about;
    }

    /// Adds every entry and subsection of @p other (merging same names).
    void
    merge (const SectionSpec &other);

    const EntrySpec *
    find_entry (const std::string &name) const;
    const SectionSpec *
    find_section (const std::string &name) const;

    std::vector<std::string>
    entry_names () const;
    std::vector<std::string>
    section_names () const;

    const std::string &
    name () const
    {
      return section_name;
    }
    const std::vector<EntrySpec> &
    entries () const
    {
      return entry_list;
    }
    const std::vector<std::unique_ptr<SectionSpec>> &
    sections () const
    {
      return section_list;
    }

  private:
    std::string                               section_name;
    std::string                               about;
    std::vector<EntrySpec>                    entry_list;
    std::vector<std::unique_ptr<SectionSpec>> section_list;
  };
} // namespace cello

#endif
