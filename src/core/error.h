// Two error channels (see STYLE.md): InputError for bad input (file, line, message), caught once in
// main with exit code 2; FF_CHECK for broken invariants, which are bugs and abort with both sides printed.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

namespace ff {

// Thrown by the light formfactor executable (src/CMakeLists.txt: FF_LIGHT_BUILD) where a run needs
// a layer it leaves out (Embree, OpenEXR, HDF5, MPI, the study): its main() then hands the same
// command to the full CLI module. Not a std::exception, so no handler on the way reports it.
struct NeedsFullBuild {
    const char* what;
};

class InputError : public std::runtime_error {
public:
    // line <= 0 means "no line" (a command-line value, a whole file).
    InputError(std::string file, int line, const std::string& message)
        : std::runtime_error(format(file, line, message)), file_(std::move(file)), line_(line),
          message_(message) {}
    explicit InputError(const std::string& message) : InputError("", 0, message) {}
    // Bad input that is a value the caller chose, named by its meaning ("tolerance", "receiver rule"):
    // library code says what the value means, the CLI maps the meaning to its flag (cli/commands.cpp).
    static InputError ofParameter(const std::string& parameter, const std::string& message) {
        InputError e(parameter, 0, message);
        e.parameter_ = parameter;
        return e;
    }

    const std::string& file() const { return file_; }
    int line() const { return line_; }
    const std::string& message() const { return message_; }
    const std::string& parameter() const { return parameter_; }  // empty unless ofParameter

private:
    static std::string format(const std::string& file, int line, const std::string& message) {
        std::ostringstream s;
        if (!file.empty()) {
            s << file;
            if (line > 0) s << ':' << line;
            s << ": ";
        }
        s << message;
        return s.str();
    }
    std::string file_;
    int line_;
    std::string message_;
    std::string parameter_;
};

namespace detail {
template <class A, class B>
[[noreturn]] void checkFailed(const char* expr, const A& a, const B& b, const char* file, int line) {
    std::ostringstream s;
    s.precision(17);
    s << file << ':' << line << ": FF_CHECK(" << expr << ") failed: " << a << " vs " << b;
    std::fprintf(stderr, "%s\n", s.str().c_str());
    std::abort();
}
}  // namespace detail

}  // namespace ff

// FF_CHECK(a, op, b): e.g. FF_CHECK(n, >=, 3). Prints both sides and aborts on failure.
#define FF_CHECK(a, op, b)                                                                   \
    do {                                                                                     \
        const auto& ffCheckA_ = (a);                                                         \
        const auto& ffCheckB_ = (b);                                                         \
        if (!(ffCheckA_ op ffCheckB_))                                                       \
            ::ff::detail::checkFailed(#a " " #op " " #b, ffCheckA_, ffCheckB_, __FILE__, __LINE__); \
    } while (0)
