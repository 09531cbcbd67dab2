// render: scene → render mesh (the preset's cut-outs, --patch-size) → materials → camera and the
// visible patch of every sample → factors (a method, as compute builds it) → light per colour channel
// (render/light.h) → shading, exposure, tone map → PNG; with --compare-method the same image from a
// second method's factors at the first image's exposure, and the picture of their difference.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/row_sink.h"
#include "methods/run_report.h"
#include "io/png_writer.h"
#include "io/scene_loader.h"
#include "render/camera.h"
#include "render/light.h"
#include "render/materials.h"
#include "render/mesh.h"
#include "render/preset.h"
#include "render/rasterizer.h"
#include "render/shading.h"
#include "render/tone_map.h"

namespace ff::cli {

namespace {

// Without --method: adaptive's tolerance where patches may hide one another. An image holds 8 bits: on
// the Cornell box with its blocks (976 patches) adaptive at 1e-4 gives the image of 1e-6 within one
// level of 255 everywhere, in 2.6 s against 15 minutes.
constexpr double kRenderTolerance = 1e-4;
// Without --patch-size: this fraction of the scene's largest extent (12 × 12 pieces a Cornell wall).
constexpr double kPatchFraction = 1.0 / 12.0;

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void checkPngName(const std::string& path, const char* option) {
    if (!endsWith(path, ".png")) throw InputError(path, 0, std::string(option) + " writes a PNG image: name it *.png");
}

// What can be refused before any work.
void checkOptions(const RenderArgs& a) {
    if (a.output.empty()) throw InputError("--output", 0, "render needs the image to write: --output IMAGE.png");
    checkPngName(a.output, "--output");
    if (!a.compareOutput.empty()) checkPngName(a.compareOutput, "--compare-output");
    if (!a.difference.empty()) checkPngName(a.difference, "--difference");
    if (a.compareMethod.empty() && (!a.compareOutput.empty() || !a.difference.empty()))
        throw InputError("--compare-method", 0,
                         "--compare-output and --difference draw a second method's image: name it with "
                         "--compare-method");
    if (!a.compareMethod.empty() && a.compareOutput.empty() && a.difference.empty())
        throw InputError("--compare-method", 0,
                         "writes its image with --compare-output B.png, the difference with --difference D.png: "
                         "give one of them");
    if (a.factors.sparse)
        throw InputError("--sparse", 0, "render solves the light on the dense matrix: leave out --sparse");
    if (!std::isfinite(a.exposure)) throw InputError("--exposure", 0, "must be a finite number of stops");
    if (!(a.differenceGain >= 0.0) || !std::isfinite(a.differenceGain))
        throw InputError("--difference-gain", 0, "must be finite and >= 0 (0: automatic)");
    if (!(a.patchSize < 0.0 || std::isfinite(a.patchSize)))
        throw InputError("--patch-size", 0, "must be a finite length >= 0 (0: the scene's patches as they are)");
}

// --camera EYE:TARGET[:UP].
Camera parseCamera(const std::string& text, const Vec3& defaultUp) {
    std::vector<std::string> parts;
    size_t start = 0;
    while (true) {
        const size_t end = text.find(':', start);
        parts.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
        if (end == std::string::npos) break;
        start = end + 1;
    }
    if (parts.size() != 2 && parts.size() != 3)
        throw InputError("--camera", 0, "expected EYE:TARGET or EYE:TARGET:UP (each X,Y,Z), got '" + text + "'");
    Camera c;
    c.eye = parseVector(parts[0], "--camera");
    c.target = parseVector(parts[1], "--camera");
    c.up = parts.size() == 3 ? parseVector(parts[2], "--camera") : defaultUp;
    return c;
}

double sceneExtent(const Scene& scene) {
    Vec3 lo = scene.vertices[0], hi = lo;
    for (const Vec3& v : scene.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
    const Vec3 size = hi - lo;
    return std::max({size.x, size.y, size.z});
}

LinearSolver linearSolver(const std::string& name) {
    if (name == "lu") return LinearSolver::DenseLu;
    if (name == "bicgstab") return LinearSolver::Iterative;
    return LinearSolver::Auto;
}

struct Factors {
    Matrix f;
    std::string line;  // the console's
    nlohmann::json report;
    std::vector<std::string> warnings;
    double seconds = 0.0;
};

// compared: the second method of --compare-method, to which the method options apply where they can.
Factors computeFactors(ComputeArgs m, const Scene& mesh, bool chooseDefault, bool compared, bool quiet) {
    const auto t0 = Clock::now();
    std::string choice = "given";
    if (chooseDefault) choice = chooseExactFactors(m, mesh, kRenderTolerance);
    if (!compared && m.toleranceGiven && m.method != "auto" && m.method != "adaptive")
        throw InputError("--tolerance", 0,
                         "applies to --method auto and adaptive only (the factors here come from " + m.method + ")");
    MethodSpec spec = methodSpec(m);
    Progress progress(!quiet, "rows");
    spec.progress = [&](size_t done, size_t total) { progress(done, total); };
    const std::unique_ptr<MatrixMethod> method = makeMethod(spec);
    DenseSink sink;
    method->run(mesh, sink);
    const MethodReport& r = method->report();
    Factors f;
    f.f = std::move(sink.f);
    f.warnings = r.warnings;
    f.report = {{"method", m.method}, {"choice", choice}, {"parameters", r.parameters}, {"visibility", r.visibility}};
    f.line = m.method + r.detail + (chooseDefault ? " (no --method: " + choice + ")" : "");
    f.seconds = secondsSince(t0);
    return f;
}

struct Rendering {
    Factors factors;
    SceneLight light;
    LinearImage image;
};

Camera chooseCamera(const RenderArgs& a, const RenderPreset& preset, const Scene& mesh) {
    Camera c = a.camera.empty() ? framingCamera(mesh, preset.viewDirection, preset.up, a.fov, a.width, a.height)
                                : parseCamera(a.camera, preset.up);
    c.fovY = a.fov;
    c.width = a.width;
    c.height = a.height;
    return c;
}

std::string vectorText(const Vec3& v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.6g,%.6g,%.6g", v.x, v.y, v.z);
    return buf;
}

nlohmann::json vectorJson(const Vec3& v) {
    return {v.x, v.y, v.z};
}

nlohmann::json lightJson(const SceneLight& light) {
    return {{"solver", light.solver},
            {"iterations", light.iterations},
            {"residual", light.residual},
            {"max_row_sum", light.maxRowSum}};
}

// Everything before the factors: the mesh, its materials, the camera and what each sample sees.
struct Setup {
    Scene scene;
    RenderPreset preset;
    double patchSize = 0.0;
    Scene mesh;
    PatchMaterials materials;
    Camera camera;
    CameraFrame frame;
    SampleBuffer samples;
};

Setup prepare(const RenderArgs& a) {
    Setup s;
    ReadOptions readOptions;
    readOptions.strictPlanarity = a.factors.strictPlanarity;
    s.scene = loadScene(a.factors.scene, readOptions);
    s.preset = renderPreset(s.scene);
    s.patchSize = a.patchSize < 0.0 ? kPatchFraction * sceneExtent(s.scene) : a.patchSize;
    s.mesh = refineScene(s.scene, s.patchSize, s.preset.cutouts);
    Materials materials = presetMaterials(s.preset, s.mesh);
    if (!a.lights.empty()) setLights(materials, a.lights, s.mesh);
    if (!a.materials.empty()) readMaterials(materials, a.materials, s.mesh);
    s.materials = patchMaterials(materials, s.mesh);
    // The camera before the factors: one that sees nothing is refused before the long part.
    s.camera = chooseCamera(a, s.preset, s.mesh);
    s.frame = cameraFrame(s.camera, s.mesh);
    s.samples = rasterize(s.mesh, s.frame, a.samples);
    if (std::all_of(s.samples.patch.begin(), s.samples.patch.end(),
                    [](int32_t p) { return p == SampleBuffer::kNoPatch; }))
        throw InputError::ofParameter("camera", "the camera at " + vectorText(s.camera.eye) + " looking at " +
                                                    vectorText(s.camera.target) +
                                                    " sees no front face of the scene: nothing to draw");
    return s;
}

Rendering renderWith(const ComputeArgs& m, bool chooseDefault, bool compared, const RenderArgs& a, const Setup& s) {
    Rendering r;
    r.factors = computeFactors(m, s.mesh, chooseDefault, compared, a.quiet);
    r.light = solveSceneLight(r.factors.f, s.mesh, s.materials, linearSolver(a.solver));
    const std::vector<std::vector<Rgb>> corners =
        a.smooth ? vertexRadiosity(s.mesh, r.light.radiosity) : std::vector<std::vector<Rgb>>{};
    r.image = shadeImage(s.mesh, s.frame, s.samples, r.light.radiosity, corners);
    return r;
}

void writeImage(const std::string& path, const DisplayImage& image) {
    writePng(path, image.width, image.height, image.rgb);
}

// --compare-method: the second image at the first one's exposure, the difference, and what they say.
nlohmann::json compare(const RenderArgs& a, const Setup& s, const Rendering& first, double exposure, ToneMap toneMap,
                       std::vector<std::string>& warnings, std::string& line) {
    ComputeArgs m = a.factors;
    m.method = a.compareMethod;
    const Rendering second = renderWith(m, false, true, a, s);
    for (const auto* list : {&second.factors.warnings, &second.light.warnings})
        warnings.insert(warnings.end(), list->begin(), list->end());
    if (!a.compareOutput.empty()) writeImage(a.compareOutput, displayImage(second.image, exposure, toneMap));
    const ImageDifference d = imageDifference(first.image, second.image, exposure);
    const double gain = a.differenceGain > 0.0 ? a.differenceGain : d.p99 > 0.0 ? 1.0 / d.p99 : 1.0;
    if (!a.difference.empty()) writeImage(a.difference, differenceImage(first.image, second.image, exposure, gain));
    const LightDifference patches = lightDifference(first.light, second.light, s.mesh);
    char text[320];
    std::snprintf(text, sizeof text,
                  "%s in %.3g s\n           radiosity: max %.3g, rms %.3g of the mean; image (of white): max %.3g, rms "
                  "%.3g, 99th percentile %.3g, drawn x%.4g",
                  second.factors.line.c_str(), second.factors.seconds, patches.max, patches.rms, d.max, d.rms, d.p99,
                  gain);
    line = text;
    return {{"factors", second.factors.report},
            {"factors_seconds", second.factors.seconds},
            {"light", lightJson(second.light)},
            {"output", a.compareOutput},
            {"difference", a.difference},
            {"difference_gain", gain},
            {"radiosity_difference", {{"max", patches.max}, {"rms", patches.rms}, {"relative_to", "mean radiosity"}}},
            {"image_difference", {{"max", d.max}, {"rms", d.rms}, {"p99", d.p99}, {"pixels", d.pixels}}}};
}

nlohmann::json renderReport(const RenderArgs& a, const Setup& s, const Rendering& first, double exposure) {
    nlohmann::json report;
    report["formfactor_version"] = FF_VERSION;
    report["command"] = "render";
    report["scene"] = sceneJson(s.scene);
    report["preset"] = s.preset.name;
    report["mesh"] = {{"patch_size", s.patchSize}, {"patches", s.mesh.patches.size()}, {"surfaces", s.mesh.surfaces}};
    report["materials"] = a.materials;
    report["factors"] = first.factors.report;
    report["factors_seconds"] = first.factors.seconds;
    report["light"] = lightJson(first.light);
    report["camera"] = {{"eye", vectorJson(s.camera.eye)},
                        {"target", vectorJson(s.camera.target)},
                        {"up", vectorJson(s.camera.up)},
                        {"fov_degrees", s.camera.fovY},
                        {"width", s.camera.width},
                        {"height", s.camera.height},
                        {"samples_per_pixel", a.samples * a.samples}};
    report["image"] = {{"output", a.output},
                       {"exposure", exposure},
                       {"exposure_stops", a.exposure},
                       {"tone_map", a.toneMap},
                       {"smooth", a.smooth}};
    return report;
}

void printSummary(const RenderArgs& a, const Setup& s, const Rendering& first, double exposure,
                  const std::string& compareLine, double seconds) {
    std::printf("scene      %s (%zu patches; render mesh %zu patches at patch size %.4g; preset %s)\n",
                s.scene.source.c_str(), s.scene.patches.size(), s.mesh.patches.size(), s.patchSize,
                s.preset.name.c_str());
    std::printf("factors    %s in %.3g s\n", first.factors.line.c_str(), first.factors.seconds);
    std::printf("light      %s, residual %.3g, max row sum %.17g\n", first.light.solver.c_str(), first.light.residual,
                first.light.maxRowSum);
    std::printf("camera     eye %s, target %s, up %s, fov %g, %dx%d, %dx%d samples a pixel\n",
                vectorText(s.camera.eye).c_str(), vectorText(s.camera.target).c_str(), vectorText(s.camera.up).c_str(),
                s.camera.fovY, s.camera.width, s.camera.height, a.samples, a.samples);
    std::printf("image      %s (%s shading, exposure %.4g, tone map %s)\n", a.output.c_str(),
                a.smooth ? "smooth" : "flat", exposure, a.toneMap.c_str());
    if (!compareLine.empty()) std::printf("compare    %s\n", compareLine.c_str());
    if (!a.compareOutput.empty()) std::printf("compared   %s\n", a.compareOutput.c_str());
    if (!a.difference.empty()) std::printf("difference %s\n", a.difference.c_str());
    std::printf("total      %.3g s\n", seconds);
}

}  // namespace

int runRender(const RenderArgs& a) {
    const auto t0 = Clock::now();
    checkOptions(a);
    const ToneMap toneMap = a.toneMap == "reinhard" ? ToneMap::Reinhard : ToneMap::Clamp;
    const Setup s = prepare(a);
    const Rendering first = renderWith(a.factors, !a.methodGiven, false, a, s);
    const double exposure = autoExposure(first.image) * std::exp2(a.exposure);
    writeImage(a.output, displayImage(first.image, exposure, toneMap));
    std::vector<std::string> warnings = s.scene.warnings;
    for (const auto* list : {&first.factors.warnings, &first.light.warnings})
        warnings.insert(warnings.end(), list->begin(), list->end());
    std::string compareLine;
    const nlohmann::json compared =
        a.compareMethod.empty() ? nlohmann::json() : compare(a, s, first, exposure, toneMap, warnings, compareLine);

    for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    if (!a.report.empty()) {
        nlohmann::json report = renderReport(a, s, first, exposure);
        if (!compared.is_null()) report["compare"] = compared;
        report["seconds"] = secondsSince(t0);
        report["warnings"] = warnings;
        writeFileAtomically(a.report, report.dump(2) + "\n");
    }
    if (!a.quiet) printSummary(a, s, first, exposure, compareLine, secondsSince(t0));
    return 0;
}

}  // namespace ff::cli
