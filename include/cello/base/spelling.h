// Close-spelling suggestions for misspelled names ("did you mean ...?").
#ifndef CELLO_BASE_SPELLING_H
#define CELLO_BASE_SPELLING_H

#include <string>
#include <vector>

namespace cello
{
  /// Levenshtein distance, case-insensitive.
  unsigned int
  edit_distance (const std::string &a, const std::string &b);

  /**
   * The candidate closest to @p word if it is close enough to be a likely
   * misspelling (distance at most a third of the word's length, at least
   * 2), otherwise an empty string.
   */
  std::string
  closest_match (const std::string              &word,
                 const std::vector<std::string> &candidates);

  /// " (did you mean 'x'?)" or "" when nothing is close.
  std::string
  did_you_mean (const std::string              &word,
                const std::vector<std::string> &candidates);

  /// "'a', 'b', 'c'"
  std::string
  quoted_list (const std::vector<std::string> &names);
} // namespace cello

#endif
