// A number inside an error or warning message: 6 significant digits (printf's %g), enough to tell
// the user which value was meant without the noise of a round-trip form.
#pragma once
#include <cstdio>
#include <string>

namespace ff {

inline std::string messageNumber(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return text;
}

}  // namespace ff
