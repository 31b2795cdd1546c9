// "Did you mean": the known name nearest to a mistyped one, for the front ends' messages
// (an unknown subcommand, option or manifest field).
#pragma once

#include <string>
#include <vector>

namespace envmap {

// The optimal string alignment distance (Levenshtein's insertions, deletions and
// substitutions, plus transpositions of two neighbours, each 1), case-sensitive.
int editDistance(const std::string& a, const std::string& b);

// The candidate nearest to `word`, if it is near enough to be a slip: at most 1 edit for
// words of up to 4 characters, 2 up to 8, 3 beyond (git's and cargo's rule of thumb), or a
// candidate that `word` begins ("--arr" -> "--arrangement"). Ties go to the first listed.
// "" when none is.
std::string nearestName(const std::string& word, const std::vector<std::string>& candidates);

// " (did you mean 'NAME'?)" for nearestName, or "".
std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace envmap
