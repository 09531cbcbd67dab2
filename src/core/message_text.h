// Words of the input inside an error or warning message (the readers', the boundary conditions', the
// materials').
#pragma once
#include <string>
#include <string_view>

namespace ff {

// 's' in single quotes, for naming a word of the input in a message. Appended piece by piece:
// `"'" + std::string(s)` trips GCC 12's false -Wrestrict at -O3.
inline std::string inQuotes(std::string_view s) {
    std::string q;
    q.reserve(s.size() + 2);
    q.push_back('\'');
    q.append(s);
    q.push_back('\'');
    return q;
}

}  // namespace ff
