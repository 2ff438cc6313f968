#include <cello/base/exceptions.h>
#include <cello/base/parameter_values.h>

#include <cstdlib>
#include <stdexcept>

namespace cello
{
  namespace
  {
    std::string
    trim (const std::string &text)
    {
      const auto first = text.find_first_not_of (" \t");
      if (first == std::string::npos)
        return "";
      const auto last = text.find_last_not_of (" \t");
      return text.substr (first, last - first + 1);
    }
  } // namespace


  std::string
  ValueOrigin::describe () const
  {
    if (file.empty ())
      return "default";
    return line > 0 ? file + ":" + std::to_string (line) : file;
  }


  ParameterValues::ParameterValues ()
    : store (std::make_shared<Store> ())
  {}


  void
  ParameterValues::set (const std::string &entry,
                        const std::string &value,
                        const ValueOrigin &origin)
  {
    store->values[path (entry)]  = value;
    store->origins[path (entry)] = origin;
  }


  ParameterValues
  ParameterValues::section (const std::string &name) const
  {
    ParameterValues view;
    view.store  = store;
    view.prefix = path (name);
    return view;
  }


  std::string
  ParameterValues::path (const std::string &entry) const
  {
    return prefix.empty () ? entry : prefix + "/" + entry;
  }


  bool
  ParameterValues::has (const std::string &entry) const
  {
    return store->values.count (path (entry)) > 0;
  }


  const std::string &
  ParameterValues::get (const std::string &entry) const
  {
    const auto it = store->values.find (path (entry));
    if (it == store->values.end ())
      throw std::logic_error ("parameter '" + path (entry) +
                              "' was never declared");
    return it->second;
  }


  double
  ParameterValues::get_double (const std::string &entry) const
  {
    return std::strtod (get (entry).c_str (), nullptr);
  }


  long
  ParameterValues::get_integer (const std::string &entry) const
  {
    return std::strtol (get (entry).c_str (), nullptr, 10);
  }


  bool
  ParameterValues::get_bool (const std::string &entry) const
  {
    const std::string &value = get (entry);
    return value == "true" || value == "yes";
  }


  std::vector<std::string>
  ParameterValues::get_list (const std::string &entry) const
  {
    std::vector<std::string> items;
    const std::string       &text = get (entry);
    if (trim (text).empty ())
      return items;
    std::string::size_type start = 0;
    while (true)
      {
        const auto comma = text.find (',', start);
        items.push_back (trim (text.substr (start, comma - start)));
        if (comma == std::string::npos)
          break;
        start = comma + 1;
      }
    return items;
  }


  std::vector<double>
  ParameterValues::get_reals (const std::string &entry) const
  {
    std::vector<double> reals;
    for (const auto &item : get_list (entry))
      reals.push_back (std::strtod (item.c_str (), nullptr));
    return reals;
  }


  std::array<double, 3>
  ParameterValues::get_point (const std::string &entry) const
  {
    const auto reals = get_reals (entry);
    if (reals.size () != 3)
      fail (entry, "expected three comma-separated numbers (x, y, z)");
    return {reals[0], reals[1], reals[2]};
  }


  const ValueOrigin &
  ParameterValues::origin (const std::string &entry) const
  {
    static const ValueOrigin by_default;
    const auto               it = store->origins.find (path (entry));
    return it == store->origins.end () ? by_default : it->second;
  }


  std::string
  ParameterValues::get_path (const std::string &entry) const
  {
    const std::string &value = get (entry);
    if (value.empty () || value.front () == '/')
      return value;
    // One rule: relative to the folder of the file that sets the value
    // (for a --set, the scene file's); defaults have none.
    return origin (entry).directory + value;
  }


  void
  ParameterValues::fail (const std::string &entry,
                         const std::string &what) const
  {
    const ValueOrigin &where = origin (entry);
    const std::string  value = has (entry) ? get (entry) : std::string ();
    const std::string  place = where.file.empty ()
                                 ? std::string ("(default value) ")
                                 : where.describe () + ": ";
    throw InputError (place + "entry '" + path (entry) + "' = '" +
                      abbreviated (value) + "': " + what);
  }


  const std::map<std::string, std::string> &
  ParameterValues::all () const
  {
    return store->values;
  }
} // namespace cello
