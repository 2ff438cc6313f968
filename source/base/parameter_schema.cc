#include <cello/base/parameter_schema.h>
#include <cello/base/spelling.h>

#include <sstream>
#include <stdexcept>

namespace cello
{
  namespace
  {
    std::string
    format_bound (const double value)
    {
      if (value >= std::numeric_limits<double>::max ())
        return "inf";
      if (value <= -std::numeric_limits<double>::max ())
        return "-inf";
      std::ostringstream out;
      out << value;
      return out.str ();
    }

    std::string
    interval (const double lower, const double upper)
    {
      return (lower <= -std::numeric_limits<double>::max () ? "(" : "[") +
             format_bound (lower) + ", " + format_bound (upper) +
             (upper >= std::numeric_limits<double>::max () ? ")" : "]");
    }
  } // namespace


  Pattern
  Pattern::real (const double lower, const double upper)
  {
    Pattern p;
    p.kind  = Kind::real;
    p.lower = lower;
    p.upper = upper;
    return p;
  }


  Pattern
  Pattern::integer (const long lower, const long upper)
  {
    Pattern p;
    p.kind  = Kind::integer;
    p.lower = static_cast<double> (lower);
    p.upper = static_cast<double> (upper);
    return p;
  }


  Pattern
  Pattern::boolean ()
  {
    Pattern p;
    p.kind    = Kind::boolean;
    p.options = {"true", "false"};
    return p;
  }


  Pattern
  Pattern::selection (std::vector<std::string> options)
  {
    Pattern p;
    p.kind    = Kind::selection;
    p.options = std::move (options);
    return p;
  }


  Pattern
  Pattern::multiple_selection (std::vector<std::string> options)
  {
    Pattern p;
    p.kind    = Kind::multiple_selection;
    p.options = std::move (options);
    return p;
  }


  Pattern
  Pattern::real_list (const unsigned int min_items,
                      const unsigned int max_items,
                      const double       lower,
                      const double       upper)
  {
    Pattern p;
    p.kind      = Kind::real_list;
    p.min_items = min_items;
    p.max_items = max_items;
    p.lower     = lower;
    p.upper     = upper;
    return p;
  }


  Pattern
  Pattern::text ()
  {
    return Pattern ();
  }


  std::string
  Pattern::description () const
  {
    switch (kind)
      {
        case Kind::real:
          return "a real number in " + interval (lower, upper);
        case Kind::integer:
          return "an integer in " + interval (lower, upper);
        case Kind::boolean:
          return "true or false";
        case Kind::selection:
          return "one of " + quoted_list (options);
        case Kind::multiple_selection:
          return "a comma-separated list of " + quoted_list (options);
        case Kind::real_list:
          {
            std::string count =
              (min_items == max_items)
                ? std::to_string (min_items)
                : std::to_string (min_items) + " to " +
                    (max_items >= static_cast<unsigned int> (
                                    std::numeric_limits<int>::max ())
                       ? std::string ("any number of")
                       : std::to_string (max_items));
            return count + " comma-separated real numbers in " +
                   interval (lower, upper);
          }
        case Kind::text:
          return "any text";
      }
    return "";
  }


  SectionSpec::SectionSpec (std::string name)
    : section_name (std::move (name))
  {}


  SectionSpec &
  SectionSpec::enter (const std::string &name)
  {
    for (auto &section : section_list)
      if (section->section_name == name)
        return *section;
    section_list.push_back (std::make_unique<SectionSpec> (name));
    return *section_list.back ();
  }


  SectionSpec &
  SectionSpec::enter_path (const std::string &path)
  {
    SectionSpec           *section = this;
    std::string::size_type start   = 0;
    while (start <= path.size ())
      {
        const auto slash = path.find ('/', start);
        section          = &section->enter (path.substr (start, slash - start));
        if (slash == std::string::npos)
          break;
        start = slash + 1;
      }
    return *section;
  }


  void
  SectionSpec::declare (const std::string &name,
                        const std::string &default_value,
                        const Pattern     &pattern,
                        const std::string &unit,
                        const std::string &documentation)
  {
    if (find_entry (name) != nullptr)
      throw std::logic_error ("entry '" + name + "' declared twice in '" +
                              section_name + "'");
    entry_list.push_back ({name, default_value, pattern, unit, documentation});
  }


  void
  SectionSpec::merge (const SectionSpec &other)
  {
    if (!other.about.empty ())
      describe (other.about);
    for (const auto &entry : other.entry_list)
      if (find_entry (entry.name) == nullptr)
        entry_list.push_back (entry);
    for (const auto &section : other.section_list)
      enter (section->section_name).merge (*section);
  }


  void
  SectionSpec::describe (const std::string &text)
  {
    about += (about.empty () ? "" : "\n\n") + text;
  }


  const EntrySpec *
  SectionSpec::find_entry (const std::string &name) const
  {
    for (const auto &entry : entry_list)
      if (entry.name == name)
        return &entry;
    return nullptr;
  }


  const SectionSpec *
  SectionSpec::find_section (const std::string &name) const
  {
    for (const auto &section : section_list)
      if (section->section_name == name)
        return section.get ();
    return nullptr;
  }


  std::vector<std::string>
  SectionSpec::entry_names () const
  {
    std::vector<std::string> names;
    for (const auto &entry : entry_list)
      names.push_back (entry.name);
    return names;
  }


  std::vector<std::string>
  SectionSpec::section_names () const
  {
    std::vector<std::string> names;
    for (const auto &section : section_list)
      names.push_back (section->section_name);
    return names;
  }
} // namespace cello
