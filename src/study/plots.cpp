// The study's gnuplot scripts, one per scene and the summary, and gnuplot run on them (study_internal.h).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "io/scene_loader.h"
#include "study/study_internal.h"

namespace ff::study_internal {

namespace fs = std::filesystem;

namespace {

std::string slug(const std::string& scene) {
    std::string s;
    for (char c : scene) {
        const bool keep = std::isalnum(static_cast<unsigned char>(c)) != 0;
        if (keep) s += c;
        else if (!s.empty() && s.back() != '_') s += '_';
    }
    while (!s.empty() && s.back() == '_') s.pop_back();
    return s;
}

std::string seriesName(const StudyRun& r) {
    return r.receivers.empty() ? r.method : r.method + " " + r.receivers;
}

bool gnuplotOnPath() {
    const char* path = std::getenv("PATH");
    if (!path) return false;
    std::stringstream s(path);
    std::string dir;
    while (std::getline(s, dir, ':')) {
        if (dir.empty()) continue;
        std::error_code ec;
        if (std::filesystem::exists(std::filesystem::path(dir) / "gnuplot", ec)) return true;
    }
    return false;
}

// One gnuplot script drawing `runs` (max error against seconds, one line per series) as NAME.png and
// NAME.svg. The data sit in the script as datablocks, so each .gp file stands alone.
std::string plotScript(const std::string& name, const std::string& title, const std::vector<StudyRun>& runs,
                       bool seriesWithScene) {
    std::vector<std::string> series;
    for (const StudyRun& r : runs) {
        std::string key = seriesName(r);
        if (seriesWithScene) key = r.scene + ": " + key;
        if (std::find(series.begin(), series.end(), key) == series.end()) series.push_back(key);
    }
    std::ostringstream o;
    o.precision(17);
    o << "# formfactor study: max |F - F_exact| against wall time\n";
    for (size_t k = 0; k < series.size(); ++k) {
        o << "$s" << k << " << EOD\n";
        for (const StudyRun& r : runs) {
            std::string key = seriesName(r);
            if (seriesWithScene) key = r.scene + ": " + key;
            // log axes: an error of 0 (exact to the last bit) is drawn at 1e-17
            if (key == series[k]) o << std::max(r.seconds, 1e-7) << ' ' << std::max(r.maxAbsError, 1e-17) << '\n';
        }
        o << "EOD\n";
    }
    o << "set logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\n";
    o << "set xlabel 'wall time (s)'\nset ylabel 'max |F - F_{exact}|'\nset grid\n";
    o << "set key outside right top font ',8'\nset title \"" << title << "\" noenhanced\n";
    std::ostringstream plot;
    plot << "plot ";
    for (size_t k = 0; k < series.size(); ++k) {
        if (k) plot << ", ";
        plot << "$s" << k << " using 1:2 with linespoints title \"" << series[k] << "\" noenhanced";
    }
    plot << "\n";
    o << "set terminal pngcairo size 1100,700\nset output '" << name << ".png'\n" << plot.str();
    o << "set terminal svg size 1100,700\nset output '" << name << ".svg'\n" << plot.str();
    o << "set output\n";
    return o.str();
}

// One panel per scene: per family the lower envelope of its runs (for each run time, the smallest
// error any run of the family reached by then), so the point methods' receiver rules show as one line;
// auto as its three tolerances, the tolerances as dashed lines.
std::string summaryScript(const std::string& name, const std::string& title, const std::vector<std::string>& scenes,
                          const std::vector<StudyRun>& runs) {
    std::ostringstream o;
    o.precision(6);
    o << "# formfactor study summary: per scene, max |F - F_reference| against wall time, every method\n";
    const std::vector<std::string>& families = summaryFamilies();
    for (size_t s = 0; s < scenes.size(); ++s) {
        for (size_t f = 0; f < families.size(); ++f) {
            std::vector<std::pair<double, double>> points;
            for (const StudyRun& r : runs)
                if (r.scene == scenes[s] && familyOf(r) == families[f])
                    points.push_back({std::max(r.seconds, 1e-7), std::max(r.maxAbsError, 1e-17)});
            std::sort(points.begin(), points.end());
            o << "$d" << s << "_" << f << " << EOD\n";
            double best = INFINITY;
            for (const auto& [t, e] : points) {
                if (families[f] != "auto" && !(e < best)) continue;  // the envelope keeps improvements only
                best = std::min(best, e);
                o << t << ' ' << e << '\n';
            }
            if (points.empty()) o << "NaN NaN\n";
            o << "EOD\n";
        }
    }
    const size_t columns = scenes.size() <= 4 ? 2 : 3;
    const size_t rows = (scenes.size() + 1 + columns - 1) / columns;  // one more panel for the key
    const auto body = [&](std::ostream& out) {
        out << "set multiplot layout " << rows << "," << columns << " title \"" << title
            << ": max |F - F_{ref}| against wall time (lower envelope per method)\" noenhanced\n";
        out << "set logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\nset grid\n";
        out << "set xlabel 'wall time (s)'\nset ylabel 'max error'\nunset key\n";
        for (size_t s = 0; s < scenes.size(); ++s) {
            out << "set title \"" << scenes[s] << "\" noenhanced\n";
            out << "plot 1e-2 with lines lc rgb '#bbbbbb' dt 2 notitle, 1e-3 with lines lc rgb '#bbbbbb' dt 2 notitle, "
                   "1e-4 with lines lc rgb '#bbbbbb' dt 2 notitle";
            for (size_t f = 0; f < families.size(); ++f) {
                out << ", $d" << s << "_" << f << " using 1:2 with "
                    << (families[f] == "auto" ? "points pt 7 ps 1.6" : "linespoints pt 7 ps 0.5") << " lt " << f + 1
                    << " title \"" << families[f] << "\" noenhanced";
            }
            out << "\n";
        }
        // The key alone in the last panel.
        out << "set key center center font ',11'\nunset border\nunset tics\nunset xlabel\nunset ylabel\nunset grid\n"
               "set title ''\nunset logscale\nset xrange [0:1]\nset yrange [0:1]\nplot ";
        for (size_t f = 0; f < families.size(); ++f) {
            if (f) out << ", ";
            out << "NaN with " << (families[f] == "auto" ? "points pt 7 ps 1.6" : "linespoints pt 7 ps 0.5") << " lt "
                << f + 1 << " title \"" << (families[f] == "auto" ? "auto (T = 1e-2, 1e-3, 1e-4)" : families[f])
                << "\" noenhanced";
        }
        out << "\nunset multiplot\n";
        out << "set border\nset tics\nunset xrange\nunset yrange\nset key default\n";
    };
    const char* colours[] = {"#000000", "#1f77b4", "#8c564b", "#e377c2", "#17becf",
                             "#d62728", "#ff7f0e", "#e6c229", "#2ca02c", "#9467bd"};
    for (size_t f = 0; f < families.size(); ++f)
        o << "set linetype " << f + 1 << " lc rgb '" << colours[f % 10] << "' lw 1.5\n";
    o << "set terminal pngcairo size " << 520 * columns << "," << 400 * rows << " font ',9'\n";
    o << "set output '" << name << ".png'\n";
    body(o);
    o << "set terminal svg size " << 520 * columns << "," << 400 * rows << " font ',9'\n";
    o << "set output '" << name << ".svg'\n";
    body(o);
    o << "set output\n";
    return o.str();
}

std::string quoteShell(const std::string& s) {
    std::string q = "'";
    for (char c : s) {
        if (c == '\'') q += "'\\''";
        else q += c;
    }
    return q + "'";
}

}  // namespace

std::vector<std::string> writePlotScripts(const fs::path& dir, const std::string& suite,
                                          const std::vector<std::string>& scenes, const std::vector<StudyRun>& runs) {
    std::vector<std::string> scripts;
    for (const std::string& spec : scenes) {
        std::vector<StudyRun> mine;
        for (const StudyRun& r : runs)
            if (r.scene == spec) mine.push_back(r);
        const std::string name = slug(spec);
        writeFileAtomically((dir / (name + ".gp")).string(), plotScript(name, spec, mine, false));
        scripts.push_back(name);
    }
    writeFileAtomically((dir / "summary.gp").string(),
                        summaryScript("summary", "formfactor study (" + suite + " suite)", scenes, runs));
    scripts.push_back("summary");
    return scripts;
}

void runGnuplot(const fs::path& dir, const std::vector<std::string>& scripts, StudyResult& result, const Say& say) {
    if (!gnuplotOnPath()) {
        result.plotNote = "gnuplot not on PATH: plots skipped (the .gp scripts are written; apt-get install gnuplot-nox)";
        say(result.plotNote);
    } else {
        result.plotted = true;
        for (const std::string& name : scripts) {
            std::string command = "cd ";
            command += quoteShell(dir.string());
            command += " && gnuplot ";
            command += quoteShell(name + ".gp");
            command += " 2>>gnuplot.log";
            const int rc = std::system(command.c_str());
            if (rc != 0 || !fs::exists(dir / (name + ".png")) || !fs::exists(dir / (name + ".svg"))) {
                result.plotted = false;
                result.plotNote = "gnuplot failed on " + name + ".gp (see gnuplot.log)";
                say(result.plotNote);
            }
        }
    }
}

}  // namespace ff::study_internal
