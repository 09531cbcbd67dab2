// The words and numbers of a .vs3 file as View3D 3.2 reads them (NREL/View3D-3.2 src/misc.c NxtWord), for the
// reader in io/vs3_reader.cpp. View3D reads a stream of words, not lines: a record starts with the
// first word of a line, its fields may run on over the following lines, and whatever is left on the
// line where a record ends is skipped when the next record starts.
//
// Lines end at LF, CRLF or a lone CR (old Mac files). Words are separated by blanks, tabs, commas
// (and form feeds, vertical tabs, NULs). A word that starts with ! or / starts a comment to the end of
// its line; a word that starts with * ends the data, as an end of file does. Both apply only where
// words are read: T and C records take the rest of their line as it is (restOfLine).
//
// Differs from NxtWord in reading CR as a line end everywhere (View3D 3.2 keeps a CR before LF in the
// line's last word on anything but Windows, where the C library drops it), and in splitting words at
// form feeds and vertical tabs too.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ff {

struct Vs3Word {
    std::string_view text;
    int line = 0;  // 1-based
};

class Vs3Words {
public:
    // `text` must outlive the reader; a UTF-8 byte-order mark at its start is skipped.
    explicit Vs3Words(std::string_view text);

    // The first word of the next line that has one, skipping what is left of the current line
    // (View3D's NxtWord flag 1). Empty at the end of the data.
    std::optional<Vs3Word> nextLine();
    // The next word, on the current line or the next one that has words (NxtWord flag 0). Empty at
    // the end of the data.
    std::optional<Vs3Word> next();
    // What next() would return, without reading it.
    std::optional<Vs3Word> peek() const;
    // The rest of the current line after the last word read, as written (NxtWord flag 2): comment
    // characters and * included. The line is used up.
    std::string_view restOfLine();
    // The words left on the current line (up to a comment), used up.
    std::vector<Vs3Word> restOfLineWords();

    // The line of the last word read (0 before the first).
    int line() const { return started_ ? static_cast<int>(line_) + 1 : 0; }

private:
    bool enterLine(size_t line);
    std::optional<Vs3Word> take();

    std::vector<std::string_view> lines_;
    size_t line_ = 0;                      // index into lines_ of the current line
    std::vector<std::string_view> words_;  // the current line's words up to a comment
    size_t word_ = 0;                      // next word of words_
    bool started_ = false;
    bool ended_ = false;  // a * was met
};

// A whole word as a number (View3D's FltCon, IntCon: no stray characters, a leading + allowed).
// vs3Real throws InputError(source, line, ...) naming `what` for anything else, NaN and infinities
// included (View3D takes "nan" and then computes nothing meaningful); vs3Integer for anything but an
// integer within long long.
double vs3Real(std::string_view word, std::string_view what, const std::string& source, int line);
long long vs3Integer(std::string_view word, std::string_view what, const std::string& source, int line);
// The same as vs3Real without throwing: empty for anything that is not a finite number.
std::optional<double> tryVs3Real(std::string_view word);

}  // namespace ff
