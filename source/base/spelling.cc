#include <cello/base/spelling.h>

#include <algorithm>
#include <cctype>

namespace cello
{
  unsigned int
  edit_distance (const std::string &a, const std::string &b)
  {
    std::vector<unsigned int> previous (b.size () + 1), current (b.size () + 1);
    for (unsigned int j = 0; j <= b.size (); ++j)
      previous[j] = j;
    for (unsigned int i = 1; i <= a.size (); ++i)
      {
        current[0] = i;
        for (unsigned int j = 1; j <= b.size (); ++j)
          {
            const bool same =
              std::tolower (static_cast<unsigned char> (a[i - 1])) ==
              std::tolower (static_cast<unsigned char> (b[j - 1]));
            current[j] = std::min ({previous[j] + 1,
                                    current[j - 1] + 1,
                                    previous[j - 1] + (same ? 0 : 1)});
          }
        std::swap (previous, current);
      }
    return previous[b.size ()];
  }


  std::string
  closest_match (const std::string              &word,
                 const std::vector<std::string> &candidates)
  {
    const unsigned int allowed =
      std::max<unsigned int> (2, static_cast<unsigned int> (word.size () / 3));
    std::string  best;
    unsigned int best_distance = allowed + 1;
    for (const auto &candidate : candidates)
      {
        const unsigned int d = edit_distance (word, candidate);
        if (d < best_distance)
          {
            best          = candidate;
            best_distance = d;
          }
      }
    return best;
  }


  std::string
  did_you_mean (const std::string              &word,
                const std::vector<std::string> &candidates)
  {
    const std::string match = closest_match (word, candidates);
    return match.empty () ? "" : " (did you mean '" + match + "'?)";
  }


  std::string
  quoted_list (const std::vector<std::string> &names)
  {
    std::string out;
    for (const auto &name : names)
      out += (out.empty () ? "'" : ", '") + name + "'";
    return out;
  }
} // namespace cello
