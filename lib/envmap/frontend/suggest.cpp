#include <envmap/frontend/suggest.h>

#include <algorithm>

namespace envmap {

int editDistance(const std::string& a, const std::string& b) {
    const size_t n = a.size(), m = b.size();
    // Three rows of the dynamic programme: i - 2, i - 1 and i (Damerau's transposition
    // looks two rows back).
    std::vector<int> prev2(m + 1), prev(m + 1), cur(m + 1);
    for (size_t j = 0; j <= m; ++j) prev[j] = static_cast<int>(j);
    for (size_t i = 1; i <= n; ++i) {
        cur[0] = static_cast<int>(i);
        for (size_t j = 1; j <= m; ++j) {
            const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                cur[j] = std::min(cur[j], prev2[j - 2] + 1);
        }
        std::swap(prev2, prev);
        std::swap(prev, cur);
    }
    return prev[m];
}

std::string nearestName(const std::string& word, const std::vector<std::string>& candidates) {
    if (word.empty()) return "";
    const int allowed = word.size() <= 4 ? 1 : word.size() <= 8 ? 2 : 3;
    std::string best;
    int bestDistance = allowed + 1;
    for (const std::string& c : candidates) {
        if (c == word) return c;
        const int d = editDistance(word, c);
        if (d < bestDistance) best = c, bestDistance = d;
    }
    if (!best.empty()) return best;
    for (const std::string& c : candidates)  // an unambiguous abbreviation
        if (word.size() >= 3 && c.rfind(word, 0) == 0) {
            if (!best.empty()) return "";
            best = c;
        }
    return best;
}

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates) {
    const std::string n = nearestName(word, candidates);
    return n.empty() ? "" : " (did you mean '" + n + "'?)";
}

}  // namespace envmap
