// View3D 3.2's word reader (src/misc.c NxtWord, NxtLine) over a whole file held in memory; see
// io/vs3_words.h for where it differs.
#include "io/vs3_words.h"

#include <charconv>
#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "core/message_text.h"

namespace ff {

namespace {


std::string_view withoutPlus(std::string_view t) {
    if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);  // from_chars refuses '+'
    return t;
}

bool isSeparator(char c) {
    return c == ' ' || c == '\t' || c == ',' || c == '\f' || c == '\v' || c == '\0';
}

// A line's words up to a comment (a word starting with ! or /; inside a word both are plain
// characters), into `out` (cleared first; its capacity is kept from line to line).
void splitWords(std::string_view line, std::vector<std::string_view>& out) {
    out.clear();
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && isSeparator(line[i])) ++i;
        if (i >= line.size() || line[i] == '!' || line[i] == '/') break;
        const size_t start = i;
        while (i < line.size() && !isSeparator(line[i])) ++i;
        out.push_back(line.substr(start, i - start));
    }
}

// The first word of a line as splitWords finds it; empty where the line has none.
std::string_view firstWord(std::string_view line) {
    size_t i = 0;
    while (i < line.size() && isSeparator(line[i])) ++i;
    if (i >= line.size() || line[i] == '!' || line[i] == '/') return {};
    const size_t start = i;
    while (i < line.size() && !isSeparator(line[i])) ++i;
    return line.substr(start, i - start);
}

}  // namespace

std::optional<double> tryVs3Real(std::string_view word) {
    const std::string_view t = withoutPlus(word);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
    if (end != t.data() + t.size() || ec == std::errc::invalid_argument) return std::nullopt;
    if (ec == std::errc::result_out_of_range) {
        const std::string copy(t);  // from_chars reports underflow and overflow alike
        value = std::strtod(copy.c_str(), nullptr);
    }
    if (!std::isfinite(value)) return std::nullopt;
    return value;
}

double vs3Real(std::string_view word, std::string_view whatView, const std::string& source, int line) {
    if (const std::optional<double> v = tryVs3Real(word)) return *v;
    const std::string what(whatView);
    const std::string_view t = withoutPlus(word);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
    if (end != t.data() + t.size() || ec == std::errc::invalid_argument)
        throw InputError(source, line, "expected a number for " + what + ", got " + inQuotes(word));
    if (std::isnan(value)) throw InputError(source, line, what + " " + inQuotes(word) + " is NaN");
    if (ec == std::errc::result_out_of_range)
        throw InputError(source, line, what + " " + inQuotes(word) + " is too large for a double");
    throw InputError(source, line, what + " " + inQuotes(word) + " is infinite");
}

long long vs3Integer(std::string_view word, std::string_view whatView, const std::string& source, int line) {
    const std::string_view t = withoutPlus(word);
    long long value = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
    if (ec == std::errc{} && end == t.data() + t.size()) return value;
    const std::string what(whatView);
    if (ec == std::errc::result_out_of_range)
        throw InputError(source, line, what + " " + inQuotes(word) + " is too large");
    throw InputError(source, line, "expected an integer for " + what + ", got " + inQuotes(word));
}

Vs3Words::Vs3Words(std::string_view text) {
    if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
    size_t start = 0;
    for (size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '\n' && text[i] != '\r') continue;
        lines_.push_back(text.substr(start, i - start));
        if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
        start = i + 1;
    }
    if (start < text.size()) lines_.push_back(text.substr(start));
}

bool Vs3Words::enterLine(size_t line) {
    line_ = line;
    splitWords(lines_[line], words_);
    word_ = 0;
    started_ = true;
    return !words_.empty();
}

std::optional<Vs3Word> Vs3Words::take() {
    const std::string_view w = words_[word_++];
    if (w.front() == '*') {
        ended_ = true;
        return std::nullopt;
    }
    return Vs3Word{w, static_cast<int>(line_) + 1};
}

std::optional<Vs3Word> Vs3Words::nextLine() {
    if (ended_) return std::nullopt;
    for (size_t k = started_ ? line_ + 1 : 0; k < lines_.size(); ++k)
        if (enterLine(k)) return take();
    ended_ = true;
    return std::nullopt;
}

std::optional<Vs3Word> Vs3Words::next() {
    if (ended_) return std::nullopt;
    if (started_ && word_ < words_.size()) return take();
    return nextLine();
}

std::optional<Vs3Word> Vs3Words::peek() const {
    if (ended_) return std::nullopt;
    auto first = [](std::string_view w, size_t line) -> std::optional<Vs3Word> {
        if (w.front() == '*') return std::nullopt;
        return Vs3Word{w, static_cast<int>(line) + 1};
    };
    if (started_ && word_ < words_.size()) return first(words_[word_], line_);
    for (size_t k = started_ ? line_ + 1 : 0; k < lines_.size(); ++k) {
        const std::string_view w = firstWord(lines_[k]);
        if (!w.empty()) return first(w, k);
    }
    return std::nullopt;
}

std::string_view Vs3Words::restOfLine() {
    if (!started_ || ended_) return {};
    const std::string_view line = lines_[line_];
    size_t from = 0;
    if (word_ > 0) {
        const std::string_view last = words_[word_ - 1];
        from = static_cast<size_t>(last.data() + last.size() - line.data());
    }
    word_ = words_.size();
    return line.substr(from);
}

std::vector<Vs3Word> Vs3Words::restOfLineWords() {
    std::vector<Vs3Word> out;
    if (!started_ || ended_) return out;
    for (; word_ < words_.size(); ++word_) out.push_back({words_[word_], static_cast<int>(line_) + 1});
    return out;
}

}  // namespace ff
