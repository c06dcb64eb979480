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

namespace {

// Where `line`'s continuation lines start: after its first run of two or more spaces past the
// leading ones (the description column), or at its leading spaces. A column past half the
// width would leave too little room; the leading spaces are used then.
size_t hangingIndent(std::string_view line, size_t width) {
    const size_t leading = std::min(line.find_first_not_of(' '), line.size());
    const size_t gap = line.find("  ", leading);
    if (gap != std::string_view::npos) {
        const size_t column = line.find_first_not_of(' ', gap);
        if (column != std::string_view::npos && column <= width / 2) {
            return column;
        }
    }
    return leading;
}

void wrapLine(std::string_view line, size_t width, std::string& out) {
    if (line.size() <= width) {
        out.append(line);
        return;
    }
    const size_t indent = hangingIndent(line, width);
    // The part before the indent (the option's name column) stays on the first line.
    std::string current(line.substr(0, indent));
    bool empty = true;  // no word on `current` yet
    size_t at = indent;
    while (at < line.size()) {
        const size_t start = line.find_first_not_of(' ', at);
        if (start == std::string_view::npos) {
            break;
        }
        const size_t end = std::min(line.find(' ', start), line.size());
        const std::string_view word = line.substr(start, end - start);
        if (!empty && current.size() + 1 + word.size() > width) {
            out += current;
            out += '\n';
            current.assign(indent, ' ');
            empty = true;
        }
        if (!empty) {
            current += ' ';
        } else if (current.size() < indent) {
            current.resize(indent, ' ');
        }
        current += word;
        empty = false;
        at = end;
    }
    out += current;
}

}  // namespace

std::string wrapColumns(std::string_view text, size_t width) {
    std::string out;
    size_t start = 0;
    while (start <= text.size()) {
        const size_t newline = text.find('\n', start);
        const size_t end = newline == std::string_view::npos ? text.size() : newline;
        wrapLine(text.substr(start, end - start), width, out);
        if (newline == std::string_view::npos) {
            break;
        }
        out += '\n';
        start = newline + 1;
    }
    return out;
}

}  // namespace morph
