// libFuzzer: the prm reader, the --set parser and the resolver against a
// schema with every kind of pattern. Input: the prm text, then after a
// line "--set" one override per line. Bad input must end in InputError;
// anything else (a crash, a sanitizer report, another exception) is a bug.
#include <cello/base/exceptions.h>
#include <cello/base/parameter_handler.h>
#include <cello/base/prm_reader.h>

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

namespace
{
  cello::SectionSpec
  make_schema ()
  {
    using cello::Pattern;
    cello::SectionSpec schema;
    auto              &scene = schema.enter ("Scene");
    scene.declare ("Name", "x", Pattern::text (), "", "");
    scene.declare ("End time", "1", Pattern::real (0), "s", "");
    scene.declare ("Steps", "1", Pattern::integer (1, 1000), "", "");
    scene.declare ("Integrator",
                   "a",
                   Pattern::selection ({"a", "b c"}),
                   "",
                   "");
    scene.declare ("Effects",
                   "",
                   Pattern::multiple_selection ({"gravity", "contact"}),
                   "",
                   "");
    scene.declare ("On", "true", Pattern::boolean (), "", "");
    auto &cells = schema.enter ("Cells");
    cells.declare ("Centre", "0, 0, 0", Pattern::real_list (3, 3), "µm", "");
    cells.declare ("Radii", "1", Pattern::real_list (1, 8, 0), "µm", "");
    auto &sub = cells.enter ("Sub");
    sub.declare ("Value", "1", Pattern::real (-1, 1), "", "");
    return schema;
  }

  const std::string &
  scratch_file ()
  {
    static const std::string name =
      "/tmp/cello-fuzz-prm-" + std::to_string (getpid ()) + ".prm";
    return name;
  }
} // namespace

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t *data, std::size_t size)
{
  static const cello::SectionSpec schema = make_schema ();
  const std::string input (reinterpret_cast<const char *> (data), size);
  const auto        split = input.find ("\n--set\n");
  std::string       prm   = input.substr (0, split);
  {
    std::ofstream out (scratch_file (), std::ios::binary | std::ios::trunc);
    out << prm;
  }
  try
    {
      std::vector<cello::Assignment> assignments =
        cello::read_prm_file (scratch_file ());
      if (split != std::string::npos)
        {
          std::size_t start = split + 7;
          while (start <= input.size ())
            {
              const auto end = input.find ('\n', start);
              const auto line =
                input.substr (start,
                              end == std::string::npos ? std::string::npos
                                                       : end - start);
              assignments.push_back (cello::parse_override (line));
              if (end == std::string::npos)
                break;
              start = end + 1;
            }
        }
      std::vector<std::string>     notes;
      const cello::ParameterValues values = cello::resolve_parameters (
        schema,
        assignments,
        [] (const std::string &) { return std::string (); },
        notes);
      (void)values.get_double ("Scene/End time");
      (void)values.get_reals ("Cells/Radii");
    }
  catch (const cello::InputError &)
    {
      // Refused with a message: what bad input must get.
    }
  return 0;
}
