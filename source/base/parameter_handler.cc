// The only place where cello's parameters meet deal.II.
#include <cello/base/exceptions.h>
#include <cello/base/parameter_handler.h>
#include <cello/base/spelling.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>

#include <set>

namespace cello
{
  namespace
  {
    std::unique_ptr<dealii::Patterns::PatternBase>
    to_deal_ii (const Pattern &p)
    {
      using namespace dealii::Patterns;
      const auto join = [] (const std::vector<std::string> &options) {
        std::string joined;
        for (const auto &o : options)
          joined += (joined.empty () ? "" : "|") + o;
        return joined;
      };
      const auto bound = [] (const double v) {
        return std::max (std::min (v, Double::max_double_value),
                         Double::min_double_value);
      };
      switch (p.kind)
        {
          case Pattern::Kind::real:
            return std::make_unique<Double> (bound (p.lower), bound (p.upper));
          case Pattern::Kind::integer:
            return std::make_unique<Integer> (static_cast<int> (p.lower),
                                              static_cast<int> (p.upper));
          case Pattern::Kind::boolean:
            return std::make_unique<Bool> ();
          case Pattern::Kind::selection:
            return std::make_unique<Selection> (join (p.options));
          case Pattern::Kind::multiple_selection:
            return std::make_unique<MultipleSelection> (join (p.options));
          case Pattern::Kind::real_list:
            return std::make_unique<List> (Double (bound (p.lower),
                                                   bound (p.upper)),
                                           p.min_items,
                                           p.max_items,
                                           ",");
          case Pattern::Kind::text:
            return std::make_unique<Anything> ();
        }
      return std::make_unique<Anything> ();
    }

    std::string
    documentation_with_unit (const EntrySpec &entry)
    {
      return entry.unit.empty ()
               ? entry.documentation
               : entry.documentation + " [" + entry.unit + "]";
    }

    void
    declare (const SectionSpec &section, dealii::ParameterHandler &prm)
    {
      for (const auto &entry : section.entries ())
        prm.declare_entry (entry.name,
                           entry.default_value,
                           *to_deal_ii (entry.pattern),
                           documentation_with_unit (entry));
      for (const auto &sub : section.sections ())
        {
          prm.enter_subsection (sub->name ());
          declare (*sub, prm);
          prm.leave_subsection ();
        }
    }

    void
    collect (const SectionSpec                        &section,
             dealii::ParameterHandler                 &prm,
             const std::string                        &prefix,
             ParameterValues                          &values,
             const std::map<std::string, ValueOrigin> &origins)
    {
      for (const auto &entry : section.entries ())
        {
          const std::string path = prefix + entry.name;
          const auto        it   = origins.find (path);
          values.set (path,
                      prm.get (entry.name),
                      it == origins.end () ? ValueOrigin () : it->second);
        }
      for (const auto &sub : section.sections ())
        {
          prm.enter_subsection (sub->name ());
          collect (*sub, prm, prefix + sub->name () + "/", values, origins);
          prm.leave_subsection ();
        }
    }

    // A single offending item of a list, for a sharper message.
    std::string
    offending_item (const Pattern &pattern, const std::string &value)
    {
      if (pattern.kind != Pattern::Kind::selection &&
          pattern.kind != Pattern::Kind::multiple_selection)
        return "";
      std::string::size_type start = 0;
      while (true)
        {
          const auto  comma = value.find (',', start);
          std::string item  = value.substr (start, comma - start);
          item.erase (0, item.find_first_not_of (" \t"));
          item.erase (item.find_last_not_of (" \t") + 1);
          bool known = false;
          for (const auto &o : pattern.options)
            known = known || o == item;
          if (!known)
            return "'" + item + "' is not one of them" +
                   did_you_mean (item, pattern.options);
          if (comma == std::string::npos)
            return "";
          start = comma + 1;
        }
    }
  } // namespace


  ParameterValues
  resolve_parameters (const SectionSpec             &schema,
                      const std::vector<Assignment> &assignments,
                      const IgnoredSection          &ignored,
                      std::vector<std::string>      &notes)
  {
    dealii::ParameterHandler prm;
    declare (schema, prm);

    std::map<std::string, ValueOrigin> origins;
    std::set<std::string>              noted;
    for (const auto &a : assignments)
      {
        const std::string  where   = a.origin.describe () + ": ";
        const SectionSpec *section = &schema;
        std::string        section_path;
        bool               skip = false;
        for (std::size_t level = 0; level < a.sections.size (); ++level)
          {
            const std::string &name = a.sections[level];
            // Name the line of the "subsection" itself when there is one.
            ValueOrigin opened = a.origin;
            if (level < a.section_lines.size () && a.section_lines[level] > 0)
              opened.line = a.section_lines[level];
            const std::string at_section = opened.describe () + ": ";
            const std::string path =
              section_path.empty () ? name : section_path + "/" + name;
            const SectionSpec *sub = section->find_section (name);
            if (sub == nullptr)
              {
                const std::string why = ignored (path);
                if (!why.empty ())
                  {
                    if (noted.insert (path).second)
                      notes.push_back (at_section + "section '" + path +
                                       "' is not used: " + why);
                    skip = true;
                    break;
                  }
                throw InputError (
                  at_section + "unknown section '" + path + "'" +
                  did_you_mean (name, section->section_names ()) +
                  (section->section_names ().empty ()
                     ? std::string ("; this place has no subsections")
                     : "; known sections here: " +
                         quoted_list (section->section_names ())));
              }
            section      = sub;
            section_path = path;
          }
        if (skip)
          continue;

        const EntrySpec *entry = section->find_entry (a.entry);
        if (entry == nullptr && section_path.empty () &&
            section->entry_names ().empty ())
          throw InputError (where + "unknown entry '" + abbreviated (a.entry) +
                            "': every entry is in a section (name it "
                            "'Section/Entry', as 'Scene/End time')");
        if (entry == nullptr)
          throw InputError (
            where + "unknown entry '" + a.entry + "' in section '" +
            (section_path.empty () ? std::string ("(top level)")
                                   : section_path) +
            "'" + did_you_mean (a.entry, section->entry_names ()) +
            "; known entries: " + quoted_list (section->entry_names ()));

        // Values go into JSON, VTK, HDF5 attributes and onto the terminal.
        const std::string not_text = text_problem (a.value);
        if (!not_text.empty ())
          throw InputError (where + "entry '" + a.path () + "' = '" +
                            abbreviated (a.value) +
                            "' is not text: " + not_text +
                            " (save the file as UTF-8; values hold no "
                            "control characters)");
        const auto pattern = to_deal_ii (entry->pattern);
        if (!pattern->match (a.value))
          {
            const std::string item = offending_item (entry->pattern, a.value);
            throw InputError (
              where + "entry '" + a.path () + "' = '" + abbreviated (a.value) +
              "' is not allowed: expected " + entry->pattern.description () +
              (item.empty () ? "" : "; " + item));
          }

        for (const auto &name : a.sections)
          prm.enter_subsection (name);
        prm.set (a.entry, a.value);
        for (std::size_t i = 0; i < a.sections.size (); ++i)
          prm.leave_subsection ();
        origins[a.path ()] = a.origin;
      }

    ParameterValues values;
    collect (schema, prm, "", values, origins);
    return values;
  }


  ParameterFormat
  parse_parameter_format (const std::string &name)
  {
    if (name == "prm")
      return ParameterFormat::prm;
    if (name == "json")
      return ParameterFormat::json;
    if (name == "md")
      return ParameterFormat::markdown;
    throw InputError ("--print-parameters '" + name +
                      "': expected 'prm', 'json' or 'md'");
  }


  void
  print_parameters (const SectionSpec     &schema,
                    const ParameterValues *values,
                    const ParameterFormat  format,
                    std::ostream          &out)
  {
    if (format == ParameterFormat::markdown)
      {
        write_parameter_markdown (schema, out);
        return;
      }
    dealii::ParameterHandler prm;
    declare (schema, prm);
    if (values != nullptr)
      for (const auto &[path, value] : values->all ())
        {
          std::vector<std::string> parts;
          std::string::size_type   start = 0;
          while (true)
            {
              const auto slash = path.find ('/', start);
              parts.push_back (path.substr (start, slash - start));
              if (slash == std::string::npos)
                break;
              start = slash + 1;
            }
          for (std::size_t i = 0; i + 1 < parts.size (); ++i)
            prm.enter_subsection (parts[i]);
          prm.set (parts.back (), value);
          for (std::size_t i = 0; i + 1 < parts.size (); ++i)
            prm.leave_subsection ();
        }
    const auto style = (format == ParameterFormat::json)
                         ? dealii::ParameterHandler::JSON
                         : dealii::ParameterHandler::PRM;
    prm.print_parameters (out,
                          static_cast<dealii::ParameterHandler::OutputStyle> (
                            style |
                            dealii::ParameterHandler::KeepDeclarationOrder));
  }
} // namespace cello
