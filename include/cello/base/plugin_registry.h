// A registry of named plugins (effects, integrators, fields), filled at
// load time by one registration macro per plugin file, in the way ASPECT's
// plugins.h does it. Only the plugins a scene names are ever constructed.
#ifndef CELLO_BASE_PLUGIN_REGISTRY_H
#define CELLO_BASE_PLUGIN_REGISTRY_H

#include <cello/base/exceptions.h>
#include <cello/base/parameter_schema.h>
#include <cello/base/parameter_values.h>
#include <cello/base/spelling.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace cello
{
  /**
   * @brief The plugins of one family, by name.
   *
   * Each plugin has a name (what a scene writes), a one-line description,
   * a parameter section name ("" if it has no parameters), a function
   * declaring that section, and a factory taking the resolved values of
   * that section. Interface::plugin_family names the family in messages
   * ("effect", "integrator", "field").
   */
  template <typename Interface>
  class PluginRegistry
  {
  public:
    struct Plugin
    {
      std::string                         name;
      std::string                         description;
      std::string                         section;
      std::function<void (SectionSpec &)> declare_parameters;
      std::function<std::unique_ptr<Interface> (const ParameterValues &)>
        create;
    };

    static PluginRegistry &
    instance ()
    {
      static PluginRegistry registry;
      return registry;
    }

    bool
    add (Plugin plugin)
    {
      const std::string name = plugin.name;
      plugins.emplace (name, std::move (plugin));
      return true;
    }

    bool
    has (const std::string &name) const
    {
      return plugins.count (name) > 0;
    }

    /// The plugin @p name; an InputError listing the known ones otherwise.
    const Plugin &
    get (const std::string &name, const std::string &where) const
    {
      const auto it = plugins.find (name);
      if (it == plugins.end ())
        throw InputError (
          where + "unknown " + std::string (Interface::plugin_family) + " '" +
          name + "'" + did_you_mean (name, names ()) + "; known " +
          Interface::plugin_family + "s: " + quoted_list (names ()));
      return it->second;
    }

    /// Names in alphabetical order.
    std::vector<std::string>
    names () const
    {
      std::vector<std::string> out;
      for (const auto &p : plugins)
        out.push_back (p.first);
      return out;
    }

    const std::map<std::string, Plugin> &
    all () const
    {
      return plugins;
    }

  private:
    std::map<std::string, Plugin> plugins;
  };
} // namespace cello

/**
 * Registers plugin @p classname of family @p interface under @p name.
 * The class provides `static void declare_parameters (SectionSpec &)` and a
 * constructor from the resolved values of its section @p section.
 */
#define CELLO_REGISTER_PLUGIN(interface,                    \
                              classname,                    \
                              name,                         \
                              section,                      \
                              description)                  \
  namespace                                                 \
  {                                                         \
    const bool classname##_is_registered =                  \
      ::cello::PluginRegistry<interface>::instance ().add ( \
        {name,                                              \
         description,                                       \
         section,                                           \
         &classname::declare_parameters,                    \
         [] (const ::cello::ParameterValues &values)        \
           -> std::unique_ptr<interface> {                  \
           return std::make_unique<classname> (values);     \
         }});                                               \
  }

#endif
