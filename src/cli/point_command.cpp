// point, dump and reduce: one receiving point's row, its item buffer as OpenEXR, and the row again
// from a dump's IDs.
#include "cli/commands.h"

#include <cmath>
#include <vector>

#include "core/scene_hash.h"
#include "io/matrix_writer.h"
#include "io/scene_loader.h"
#include "methods/point_row.h"
#ifdef FF_WITH_EXR
#include "exr/item_buffer_exr.h"
#endif

namespace ff::cli {

int runPoint(const PointArgs& a) {
    const auto [at, n] = parsePointReceiver(a.at, a.normal);
    checkErrorOutput(a.method, a.rays);
#ifndef FF_WITH_EMBREE
    if (a.method == "montecarlo") noEmbree(a.method);
#endif
#ifndef FF_WITH_GL
    if (isProjectionMethod(a.method)) noGl(a.method);
#endif
    const Scene scene = loadScene(a.scene);
    printReaderWarnings(scene);
    MethodSpec spec = methodSpec(a.method, a.projection, a.rays);
    spec.order = a.order;
    const PointRow row = computePointRow(scene, at, n, spec);
    for (const std::string& w : row.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    if (!a.rays.errorOutput.empty())
        writeFileAtomically(a.rays.errorOutput, csvLine(row.sigma.data(), row.sigma.size()) + "\n");
    std::printf("%s\n", csvLine(row.f.data(), row.f.size()).c_str());
    return 0;
}

// One receiver's item buffer, rendered exactly as `point` renders it, written as OpenEXR.
int runDump(const DumpArgs& a) {
    const PointReceiver receiver = parsePointReceiver(a.at, a.normal);
    const std::string ext = a.output.size() >= 4 ? a.output.substr(a.output.size() - 4) : "";
    if (ext != ".exr" && ext != ".EXR") throw InputError(a.output, 0, "the dump is OpenEXR: --output must end in .exr");
#if defined(FF_WITH_GL) && defined(FF_WITH_EXR)
    const Scene scene = loadScene(a.scene);
    printReaderWarnings(scene);
    ProjectionRowEstimator estimator(scene, projectionOptions(a.method, a.projection));
    ItemBufferDump dump;
    estimator.setDumpSink({}, [&](ItemBufferDump& d) {
        d.point = receiver.at;  // as given, not origin + (at - origin)
        d.receiverIndex = -1;
        dump = std::move(d);
    });
    std::vector<double> row(scene.patches.size(), 0.0);
    estimator.addRow(receiver.at - scene.origin, receiver.normal, row);
    writeItemBufferExr(a.output, dump);
    size_t seen = 0;
    for (double f : row) seen += f > 0.0;
    std::printf("item buffer %s: %s, %s, %zu of %zu patches seen\n", a.output.c_str(), dump.layout.describe().c_str(),
                dump.backend.c_str(), seen, row.size());
    return 0;
#elif defined(FF_WITH_EXR)
    static_cast<void>(receiver);
    noGl(a.method);
#else
    static_cast<void>(receiver);
    noExr("dump");
#endif
}

// The row of a dump from its IDs alone: the same reduction as `point`, so the same CSV line.
int runReduce(const ReduceArgs& a) {
#ifdef FF_WITH_EXR
    const ItemBufferDump dump = readItemBufferExr(a.input);
    if (!a.scene.empty()) {
        const Scene scene = loadScene(a.scene);
        printReaderWarnings(scene);
        const std::string hash = sceneHashString(scene);
        if (hash != dump.sceneHash || scene.patches.size() != dump.patchCount) {
            throw InputError(a.input, 0,
                             "was rendered from another scene: the dump's scene (" + dump.sceneSource + ", " +
                                 std::to_string(dump.patchCount) + " patches) has hash " + dump.sceneHash + ", " +
                                 a.scene + " (" + std::to_string(scene.patches.size()) + " patches) has " + hash);
        }
    }
    const std::vector<double> row = reduceItemBufferDump(dump);
    std::printf("%s\n", csvLine(row.data(), row.size()).c_str());
    return 0;
#else
    static_cast<void>(a);
    noExr("reduce");
#endif
}

}  // namespace ff::cli
