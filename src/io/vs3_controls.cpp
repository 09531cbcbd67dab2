// The C record, after NREL/View3D-3.2 src/getdat.c GetCtrl (and GetCtrl of View3D 3.3, 3.5 for
// maxV): the same words, values and warnings, with two departures documented in io/vs3_controls.h
// (epsu and epso as tolerances; maxV ignored).
#include "io/vs3_controls.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "io/vs3_words.h"
#include "core/message_text.h"

namespace ff {

namespace {

constexpr double kView3DDefaultEps = 1e-4;
// View3D's warnings on eps (getdat.c): below it single-precision steps cannot converge; above, loose.
constexpr double kEpsWarnBelow = 0.99e-6;
constexpr double kEpsWarnAbove = 1e-2;
// For eps <= 0 View3D never converges and runs to its recursion limits; formfactor, which has none,
// uses the smallest tolerance View3D can meet.
constexpr double kEpsForNonPositive = 1e-6;

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}


std::string str(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

// GetCtrl's strtok(str, "= ,"), and tabs.
std::vector<std::string_view> controlWords(std::string_view text) {
    auto separator = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '=' || c == '\f' || c == '\v'; };
    std::vector<std::string_view> out;
    size_t i = 0;
    while (i < text.size()) {
        while (i < text.size() && separator(text[i])) ++i;
        if (i >= text.size()) break;
        const size_t start = i;
        while (i < text.size() && !separator(text[i])) ++i;
        out.push_back(text.substr(start, i - start));
    }
    return out;
}

constexpr std::array<std::string_view, 11> kView3DWords = {"eps",  "maxu", "maxo", "mino", "row", "col",
                                                           "encl", "emit", "out",  "list", "prjd"};

}  // namespace

double vs3Tolerance(const Vs3ControlState& state) {
    double eps = state.eps.value_or(state.epsOther.value_or(kView3DDefaultEps));
    if (state.epsOther) eps = std::min(eps, *state.epsOther);
    return eps;
}

void readVs3Controls(std::string_view text, int line, const std::string& source, Vs3Controls& c, Vs3ControlState& state,
                     const std::function<void(const std::string&)>& warn) {
    const std::vector<std::string_view> w = controlWords(text);
    auto fail = [&](const std::string& message) { throw InputError(source, line, message); };
    // A tolerance as View3D checks eps; empty where it cannot be one (warned).
    auto tolerance = [&](const std::string& name, std::string_view v) -> double {
        double eps = vs3Real(v, name, source, line);
        if (eps <= 0.0) {
            warn(name + "=" + std::string(v) + " is no convergence limit (View3D then runs to its recursion " +
                 "limits); formfactor uses " + str(kEpsForNonPositive));
            eps = kEpsForNonPositive;
        } else if (eps < kEpsWarnBelow) {
            warn(name + " below 1e-6: View3D warns that its single-precision steps cannot reach it");
        } else if (eps > kEpsWarnAbove) {
            warn(name + " above 1e-2: View3D warns that this convergence limit is loose");
        }
        return eps;
    };
    for (size_t k = 0; k < w.size(); k += 2) {
        const std::string name = lower(w[k]), written(w[k]);
        const bool known = std::find(kView3DWords.begin(), kView3DWords.end(), name) != kView3DWords.end();
        const std::string value = k + 1 < w.size() ? std::string(w[k + 1]) : std::string();
        if (name == "epsu" || name == "epso") {
            const std::optional<double> v = tryVs3Real(value);
            if (!v) {
                warn("control word " + inQuotes(w[k]) + " ignored: " +
                     (value.empty() ? std::string("it has no value") : inQuotes(value) + " is not a number") +
                     " (View3D 3.2 ignores " + name + " anyway)");
                continue;
            }
            const double eps = tolerance(name, value);
            state.epsOther = std::min(state.epsOther.value_or(eps), eps);
            warn(inQuotes(w[k]) + " is no control word of View3D 3.2 to 3.5 (they warn and ignore it); " +
                 "formfactor takes it as its tolerance: eps = " + str(vs3Tolerance(state)) +
                 ", the smallest of eps, epsu and epso given");
            continue;
        }
        if (name == "maxv") {
            warn("control word " + inQuotes(w[k]) +
                 " (View3D 3.3's polygon buffer size) means nothing to formfactor: "
                 "ignored");
            continue;
        }
        if (!known) {
            std::string m = "unknown control word " + inQuotes(w[k]);
            if (!value.empty())
                m += " ignored with the word after it, " + inQuotes(value) + ", as View3D does";
            else
                m += " ignored, as View3D does";
            if (w[k].front() == '!' || w[k].front() == '/') m += " (View3D reads no comments on a C line)";
            warn(m + "; View3D's control words: eps, maxU, maxO, minO, row, col, encl, emit, out, list, prjD");
            continue;
        }
        if (value.empty()) fail("control " + inQuotes(w[k]) + " has no value (write " + written + "=VALUE)");
        if (name == "eps") {
            state.eps = tolerance(name, value);
            c.eps = vs3Tolerance(state);
            continue;
        }
        const long long i = vs3Integer(value, name, source, line);
        auto inInt = [&](long long lo, long long hi) {
            if (i < lo || i > hi) fail("control " + written + "=" + value + " is out of range");
            return static_cast<int>(i);
        };
        if (name == "maxu" || name == "maxo") {
            int levels = inInt(-1000000000, 1000000000);
            if (levels < 4) {
                warn(written + "=" + value + " is raised to 4, as View3D raises it");
                levels = 4;
            }
            (name == "maxu" ? c.maxU : c.maxO) = levels;
        } else if (name == "mino") {
            c.minO = std::max(0, inInt(-1000000000, 1000000000));  // View3D: below 0 is 0
        } else if (name == "row" || name == "col") {
            int n = inInt(-1000000000, 1000000000);
            if (n < 0) {
                warn(written + "=" + value + " is read as 0 (every " + (name == "row" ? "row" : "column") +
                     "), as View3D reads it");
                n = 0;
            }
            (name == "row" ? c.row : c.col) = n;
            (name == "row" ? state.rowLine : state.colLine) = line;
        } else if (name == "encl") {
            c.encl = i != 0;
        } else if (name == "emit") {
            c.emit = i != 0;
        } else if (name == "out") {
            if (i == 2) fail("out=2 names no output format View3D 3.2 can write (0: text, 1: binary)");
            if (i != 0 && i != 1)
                fail("control " + written + "=" + value + " is out of range: 0 for text, 1 for binary");
            c.out = static_cast<int>(i);
        } else if (name == "list") {
            c.list = inInt(-1000000000, 1000000000);
        } else if (name == "prjd") {
            c.prjD = i != 0;
        }
    }
    c.eps = vs3Tolerance(state);
}

}  // namespace ff
