// The C record of a .vs3 file: View3D's control words (NREL/View3D-3.2 src/getdat.c GetCtrl; View3D
// 3.3 and 3.5 add maxV), read into Vs3Controls, for the reader in io/vs3_reader.cpp.
//
// View3D splits the rest of the C line at blanks, commas and '=' (we also split at tabs) and reads it
// as name/value pairs; names in any case. No comments on a C line: a ! or / is a word like any
// other. What it only warns about is a warning here (an unknown word, skipped with the word after it;
// maxU or maxO below 4, raised to 4; eps outside [1e-6, 1e-2]); what it refuses is an InputError (a
// value that is not a number, out= other than 0 or 1, a known word with no value).
//   eps          convergence of the integration: formfactor's tolerance
//   epsu, epso   convergence of the unobstructed and obstructed integrations in older View3D manuals;
//                View3D 3.2 to 3.5 warn and ignore them. formfactor has one tolerance for both: the
//                smallest of eps, epsu and epso given (warned); a value that is no number is ignored.
//   maxV         View3D 3.3's polygon buffer size: means nothing here, ignored with a warning.
//   maxU maxO minO list prjD   kept for writing the file back; no effect on formfactor's integration.
//   row col encl emit out      what the view3d command computes and writes (io/view3d.h).
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "io/vs3_reader.h"

namespace ff {

// What the C records of a file have said so far (a file may have several; later values win).
struct Vs3ControlState {
    std::optional<double> eps;       // the last eps=
    std::optional<double> epsOther;  // the smallest epsu= or epso=
    int rowLine = 0;                 // line of the last row= (0: none)
    int colLine = 0;
};

// Reads one C record's text (what follows the C on its line) into `controls` and `state`. Throws
// InputError(source, line, ...); calls warn(message) for each warning.
void readVs3Controls(std::string_view text, int line, const std::string& source, Vs3Controls& controls,
                     Vs3ControlState& state, const std::function<void(const std::string&)>& warn);

// The tolerance the C records ask for (eps, epsu, epso; View3D's 1e-4 when none is given).
double vs3Tolerance(const Vs3ControlState& state);

}  // namespace ff
