// study: the accuracy study (study/study.h) and its summary.
#include "cli/commands.h"

#ifdef FF_LIGHT_BUILD
#include "core/error.h"
#else
#include "study/study.h"
#endif

namespace ff::cli {

#ifdef FF_LIGHT_BUILD
int runStudyCommand(const StudyArgs&) { throw NeedsFullBuild{"the study runs every method"}; }
#else
int runStudyCommand(const StudyArgs& a) {
    StudyOptions o;
    o.suite = a.suite;
    o.outputDir = a.output;
    if (!a.quiet) o.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    const StudyResult r = runStudy(o);
    if (a.quiet) return 0;
    // Summary: per scene and series, the finest run's error and time.
    std::printf("%-32s %-22s %10s %10s %10s\n", "scene", "method (finest)", "parameter", "seconds", "max error");
    for (size_t k = 0; k < r.runs.size(); ++k) {
        const StudyRun& x = r.runs[k];
        const bool last = k + 1 == r.runs.size() || r.runs[k + 1].scene != x.scene ||
                          r.runs[k + 1].method != x.method || r.runs[k + 1].receivers != x.receivers;
        if (!last) continue;
        std::string series = x.method;
        if (!x.receivers.empty()) {
            series += " ";
            series += x.receivers;
        }
        std::printf("%-32s %-22s %10g %10.4f %10.3e\n", x.scene.c_str(), series.c_str(), x.parameter, x.seconds,
                    x.maxAbsError);
    }
    for (const std::string& s : r.skipped) std::printf("skipped %s\n", s.c_str());
    std::printf("%zu runs in %.1f s; %s/study.csv, study.json%s\n", r.runs.size(), r.seconds, a.output.c_str(),
                r.plotted ? ", *.png, *.svg" : "");
    if (!r.plotNote.empty()) std::printf("plots: %s\n", r.plotNote.c_str());
    return 0;
}

#endif

}  // namespace ff::cli
