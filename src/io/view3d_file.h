// View3D's view-factor output file (NREL/View3D-3.2 src/savevf.c SaveF0/SaveF1, read back by readvf.c):
//   text (out=0):   "View3D 3.2 out encl emit N" padded with blanks to 30 characters, newline;
//                   the N areas on one line; N lines of N factors (row i: F[i][0..N-1]); the N
//                   emissivities on one line; blank-separated.
//   binary (out=1): the same header in 32 bytes (blanks to 30, then CR LF), then float32 little-endian:
//                   N areas, N×N factors row by row, N emissivities.
// Numbers in the text form: View3D prints areas with %g, factors with %.6f and emissivities with %.3f;
// we print every number as the shortest decimal that reads back to the same double (std::to_chars),
// e.g. 0.19982489569838763, so nothing is lost (round trips are exact, and a 1e-9 factor keeps its
// digits where %.6f writes 0.000000). The layout (header, line structure, blank separators) is
// View3D's, so its own reader (fscanf "%f") and scripts that split on blanks read it unchanged. The
// header says "View3D 3.2": it names the file format, which consumers key on, not the program that
// wrote it.
#pragma once
#include <string>
#include <vector>

#include "core/matrix.h"

namespace ff {

struct View3DFile {
    std::string program = "View3D";
    std::string version = "3.2";
    int format = 0;                  // 0 text, 1 binary (View3D's `out`)
    int encl = 0;                    // the factors were normalised as an enclosure
    int emit = 0;                    // the factors include emissivities (Hottel's script-F)
    std::vector<double> area;        // N
    Matrix f;                        // N×N, F[i][j] heat-transfer convention
    std::vector<double> emissivity;  // N
    // Text form: the factors rounded to this many decimals (trailing zeros dropped), -1 for the
    // shortest round-trip form. `formfactor view3d` rounds adaptive results 2 places below their eps
    // (the rounding adds at most eps/200 to the stated error) and writes exact ones in full.
    int decimals = -1;
};

constexpr int kMaxDecimals = 15;

// The text form (format 0), whatever `format` says.
std::string formatView3DText(const View3DFile& file);

// Text or binary by file.format, atomically (no file is left behind on failure). Throws InputError.
void writeView3DFile(const std::string& path, const View3DFile& file);

// Reads either form (the header's format field tells which). Throws InputError naming the line
// (text) for a bad header, a missing or malformed number, or data after the emissivities.
View3DFile readView3DFile(const std::string& path);

}  // namespace ff
