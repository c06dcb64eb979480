#include "core/messages.h"

#include <algorithm>
#include <vector>

namespace morph {

size_t editDistance(std::string_view a, std::string_view b) {
    // d[i][j]: the distance between the first i characters of a and the first j of b, three rows
    // kept (the swap looks two rows back).
    const size_t columns = b.size() + 1;
    std::vector<size_t> twoBack(columns, 0);
    std::vector<size_t> previous(columns);
    std::vector<size_t> current(columns);
    for (size_t j = 0; j < columns; ++j) {
        previous[j] = j;
    }
    for (size_t i = 1; i <= a.size(); ++i) {
        current[0] = i;
        for (size_t j = 1; j < columns; ++j) {
            const size_t substitution = a[i - 1] == b[j - 1] ? 0 : 1;
            current[j] =
                std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + substitution});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
                current[j] = std::min(current[j], twoBack[j - 2] + 1);
            }
        }
        std::swap(twoBack, previous);
        std::swap(previous, current);
    }
    return previous[b.size()];
}

std::string closestMatch(std::string_view word, std::span<const std::string> candidates) {
    // Option dashes are not part of what was mistyped: "--ab" is not a typo of "--cd".
    const auto bare = [](std::string_view name) {
        return name.substr(std::min(name.find_first_not_of('-'), name.size()));
    };
    const std::string_view typed = bare(word);
    std::string best;
    size_t bestDistance = 0;
    for (const std::string& candidate : candidates) {
        const std::string_view known = bare(candidate);
        const size_t distance = editDistance(typed, known);
        const size_t longer = std::max(typed.size(), known.size());
        const size_t allowed = std::min<size_t>(2, (longer + 2) / 3);
        if (distance <= allowed && (best.empty() || distance < bestDistance)) {
            best = candidate;
            bestDistance = distance;
        }
    }
    return best;
}

}  // namespace morph
