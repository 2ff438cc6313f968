#include <cello/base/exceptions.h>
#include <cello/base/input_file.h>
#include <cello/base/prm_reader.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

namespace cello
{
  namespace
  {
    // Larger files are certainly not scenes; refusing them keeps a stray
    // binary from being read line by line.
    constexpr std::uintmax_t max_prm_bytes = 16 << 20;

    std::string
    trim (const std::string &text)
    {
      const auto first = text.find_first_not_of (" \t\r");
      if (first == std::string::npos)
        return "";
      const auto last = text.find_last_not_of (" \t\r");
      return text.substr (first, last - first + 1);
    }

    std::string
    directory_of (const std::string &filename)
    {
      const auto slash = filename.find_last_of ('/');
      return slash == std::string::npos ? "" : filename.substr (0, slash + 1);
    }

    bool
    starts_with_word (const std::string &line, const std::string &word)
    {
      return line.compare (0, word.size (), word) == 0 &&
             (line.size () == word.size () || line[word.size ()] == ' ' ||
              line[word.size ()] == '\t');
    }

    // The files being read, outermost first, each with the line of its
    // 'include' in the one before: for loops and for the messages.
    struct IncludeLink
    {
      std::string  file, identity;
      unsigned int line;
    };

    std::string
    chain_text (const std::vector<IncludeLink> &chain, const std::string &last)
    {
      std::string text;
      for (const auto &link : chain)
        text += link.file + " → ";
      return text + last;
    }

    void
    read_into (const std::string         &filename,
               std::vector<std::string>  &sections,
               std::vector<unsigned int> &opened_at,
               std::vector<Assignment>   &out,
               std::vector<IncludeLink>  &chain)
    {
      check_input_file (filename, "parameter", max_prm_bytes);
      std::error_code   error;
      const std::string identity =
        std::filesystem::weakly_canonical (filename, error).string ();
      chain.push_back ({filename, error ? filename : identity, 0});
      std::ifstream in (filename, std::ios::binary);

      const std::size_t outer_depth = sections.size ();
      std::string       raw;
      unsigned int      line_number = 0;
      while (std::getline (in, raw))
        {
          ++line_number;
          const unsigned int first_line = line_number;
          // A UTF-8 byte order mark (some editors write one) is not text.
          if (line_number == 1 && raw.rfind ("\xEF\xBB\xBF", 0) == 0)
            raw.erase (0, 3);
          if (raw.find ('\0') != std::string::npos)
            throw InputError (location_prefix (filename, line_number) +
                              "not a text file (contains a NUL byte)");
          // '\' at the end continues the line, as in deal.II.
          while (!raw.empty () && trim (raw).back () == '\\')
            {
              raw = trim (raw);
              raw.pop_back ();
              raw = trim (raw);
              std::string next;
              if (!std::getline (in, next))
                break;
              ++line_number;
              // A line that reads as a statement of its own was not meant
              // as the rest of a value: the '\' is a slip.
              const std::string joined =
                trim (next.substr (0, next.find ('#')));
              for (const char *word : {"set", "subsection", "end", "include"})
                if (std::string (word) == "end"
                      ? joined == "end"
                      : starts_with_word (joined, word))
                  throw InputError (
                    location_prefix (filename, line_number - 1) +
                    "the '\\' at the end of this line would join line " +
                    std::to_string (line_number) + " ('" +
                    abbreviated (joined, 60) +
                    "') into its value; remove the '\\' (or, for a value "
                    "that goes on, do not begin its next line with '" +
                    word + "')");
              raw += " " + trim (next);
            }
          const std::string line = trim (raw.substr (0, raw.find ('#')));
          if (line.empty ())
            continue;

          if (starts_with_word (line, "subsection"))
            {
              const std::string name = trim (line.substr (10));
              if (name.empty ())
                throw InputError (location_prefix (filename, first_line) +
                                  "'subsection' needs a name");
              sections.push_back (name);
              opened_at.push_back (first_line);
            }
          else if (line == "end")
            {
              if (sections.size () == outer_depth)
                throw InputError (location_prefix (filename, first_line) +
                                  "'end' without a matching 'subsection'");
              sections.pop_back ();
              opened_at.pop_back ();
            }
          else if (starts_with_word (line, "set"))
            {
              const std::string rest  = line.substr (3);
              const auto        equal = rest.find ('=');
              if (equal == std::string::npos ||
                  trim (rest.substr (0, equal)).empty ())
                throw InputError (location_prefix (filename, first_line) +
                                  "expected 'set <entry> = <value>', got '" +
                                  line + "'");
              Assignment a;
              a.sections      = sections;
              a.section_lines = opened_at;
              a.entry         = trim (rest.substr (0, equal));
              a.value         = trim (rest.substr (equal + 1));
              a.origin        = {filename, first_line, directory_of (filename)};
              out.push_back (std::move (a));
            }
          else if (starts_with_word (line, "include"))
            {
              std::string included = trim (line.substr (7));
              if (included.empty ())
                throw InputError (location_prefix (filename, first_line) +
                                  "'include' needs a file name");
              if (included.front () != '/')
                included = directory_of (filename) + included;
              const std::string here = location_prefix (filename, first_line);
              std::error_code   error;
              const std::string identity =
                std::filesystem::weakly_canonical (included, error).string ();
              for (const auto &link : chain)
                if (link.identity == (error ? included : identity))
                  throw InputError (
                    here + "'include " + trim (line.substr (7)) +
                    "' makes a loop: " + chain_text (chain, included));
              if (chain.size () >= 8)
                throw InputError (here + "'include' nested more than 8 deep: " +
                                  chain_text (chain, included));
              chain.back ().line = first_line;
              try
                {
                  read_into (included, sections, opened_at, out, chain);
                }
              catch (const InputError &e)
                {
                  // A file that cannot be opened says nothing of who
                  // included it: name the 'include' line and the chain.
                  const std::string what = e.what ();
                  if (what.rfind ("cannot open parameter file '" + included,
                                  0) == 0)
                    throw InputError (here + "'include " +
                                      trim (line.substr (7)) + "': " + what +
                                      " (included through " +
                                      chain_text (chain, included) + ")");
                  throw;
                }
            }
          else
            throw InputError (location_prefix (filename, first_line) +
                              "cannot read '" + line +
                              "': expected 'subsection NAME', 'end', "
                              "'set ENTRY = VALUE' or 'include FILE'");
        }
      if (sections.size () != outer_depth)
        throw InputError (location_prefix (filename, opened_at.back ()) +
                          "'subsection " + sections.back () +
                          "' is never closed with 'end'");
      chain.pop_back ();
    }
  } // namespace


  std::string
  Assignment::path () const
  {
    std::string p;
    for (const auto &s : sections)
      p += s + "/";
    return p + entry;
  }


  std::vector<Assignment>
  read_prm_file (const std::string &filename)
  {
    std::vector<std::string>  sections;
    std::vector<unsigned int> opened_at;
    std::vector<Assignment>   out;
    std::vector<IncludeLink>  chain;
    read_into (filename, sections, opened_at, out, chain);
    return out;
  }


  Assignment
  parse_override (const std::string &text)
  {
    const auto equal = text.find ('=');
    const auto bad   = [&] () {
      return InputError ("--set '" + abbreviated (text) +
                         "': expected \"Section/Subsection/Entry=value\"");
    };
    if (equal == std::string::npos)
      throw bad ();
    Assignment  a;
    std::string path             = trim (text.substr (0, equal));
    a.value                      = trim (text.substr (equal + 1));
    a.origin                     = {"--set " + abbreviated (text), 0, ""};
    std::string::size_type start = 0;
    while (true)
      {
        const auto        slash = path.find ('/', start);
        const std::string part  = trim (path.substr (start, slash - start));
        if (part.empty ())
          throw bad ();
        if (slash == std::string::npos)
          {
            a.entry = part;
            break;
          }
        a.sections.push_back (part);
        a.section_lines.push_back (0);
        start = slash + 1;
      }
    return a;
  }


  std::string
  last_value (const std::vector<Assignment> &assignments,
              const std::string             &path,
              const std::string             &fallback,
              ValueOrigin                   *origin)
  {
    for (auto it = assignments.rbegin (); it != assignments.rend (); ++it)
      if (it->path () == path)
        {
          if (origin != nullptr)
            *origin = it->origin;
          return it->value;
        }
    if (origin != nullptr)
      *origin = ValueOrigin ();
    return fallback;
  }
} // namespace cello
