#include "rays/malley.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "core/error.h"
#include "core/sampling.h"

namespace ff {

const char* stratificationName(Stratification s) {
    return s == Stratification::Jittered ? "jittered" : "independent";
}

MalleyRowEstimator::MalleyRowEstimator(const RayScene& rays, const MalleyOptions& options)
    : rays_(rays), options_(options), placer_(std::make_unique<EyePlacer>(rays.scene(), rays.sceneSize())) {
    FF_CHECK(options.rays, >=, 1);
}

int MalleyRowEstimator::gridSide() const {
    if (options_.stratification != Stratification::Jittered) return 0;
    int m = int(std::sqrt(double(options_.rays)));
    while (m * m > options_.rays) --m;
    while ((m + 1) * (m + 1) <= options_.rays) ++m;
    return m;
}

void MalleyRowEstimator::estimate(const Vec3& point, const Vec3& normal, uint64_t stream, Scratch& s,
                                  MalleyRow& out) const {
    const int n = options_.rays;
    const int m = gridSide();
    const int grid = m * m;
    const size_t patches = rays_.scene().patches.size();
    s.ids.resize(size_t(n));
    if (s.hits.size() != patches) {
        s.hits.assign(patches, 0);
        s.discordant.assign(patches, 0);
    }
    Rng rng(options_.seed, stream);
    Vec3 t, b;
    tangentFrame(normal, t, b);
    const EyePlacement placement = placer_->place(point, normal);
    {
        const std::lock_guard<std::mutex> lock(eyeMutex_);
        eyeStats_.add(placement);
    }
    const Vec3 origin = placement.eye;

    // Directions in packets of 16 (rtcIntersect16: measured faster than single rays, bench_rays).
    Vec3 origins[16], directions[16];
    std::fill(std::begin(origins), std::end(origins), origin);
    for (int k0 = 0; k0 < n; k0 += 16) {
        const int count = std::min(16, n - k0);
        for (int q = 0; q < count; ++q) {
            const int k = k0 + q;
            const double jx = rng.uniform(), jy = rng.uniform();
            const Vec2 u = k < grid ? gridSample(serpentineCell(k, m), m, jx, jy) : Vec2{jx, jy};
            const Vec3 local = sampleCosineHemisphere(u);
            directions[q] = local.x * t + local.y * b + local.z * normal;
        }
        rays_.firstPatches(origins, directions, count, s.ids.data() + k0);
    }
    raysCast_.fetch_add(uint64_t(n), std::memory_order_relaxed);

    // Counts; discordant pairs of consecutive strata (the collapsed-strata variance estimate).
    s.touched.clear();
    out.missed = out.backFaces = 0;
    const auto count = [&](int32_t id) {
        if (id == kRayMissed) {
            ++out.missed;
        } else if (id == kRayBackFace) {
            ++out.backFaces;
        } else {
            if (s.hits[size_t(id)]++ == 0) s.touched.push_back(uint32_t(id));
        }
    };
    const int paired = grid / 2 * 2;
    for (int k = 0; k < paired; k += 2) {
        const int32_t a = s.ids[size_t(k)], c = s.ids[size_t(k) + 1];
        count(a);
        count(c);
        if (a != c) {
            if (a >= 0) ++s.discordant[size_t(a)];
            if (c >= 0) ++s.discordant[size_t(c)];
        }
    }
    for (int k = paired; k < n; ++k) count(s.ids[size_t(k)]);
    const double unpaired = double(n - paired);

    std::sort(s.touched.begin(), s.touched.end());
    out.patches.clear();
    out.hits.clear();
    out.variance.clear();
    out.rays = uint32_t(n);
    const double nd = double(n);
    for (uint32_t j : s.touched) {
        const double p = double(s.hits[j]) / nd;
        double variance;
        if (options_.stratification == Stratification::Jittered) {
            variance = (double(s.discordant[j]) + unpaired * p * (1.0 - p)) / (nd * nd);
        } else {
            variance = n > 1 ? p * (1.0 - p) / (nd - 1.0) : 0.25;
        }
        out.patches.push_back(j);
        out.hits.push_back(s.hits[j]);
        out.variance.push_back(variance);
        s.hits[j] = 0;
        s.discordant[j] = 0;
    }
}

void MalleyRowEstimator::addRow(const Vec3& point, const Vec3& normal, std::span<double> row) {
    estimate(point, normal, calls_++, scratch_, lastRow_);
    lastVariance_.assign(row.size(), 0.0);
    const double nd = double(lastRow_.rays);
    for (size_t k = 0; k < lastRow_.patches.size(); ++k) {
        row[lastRow_.patches[k]] += double(lastRow_.hits[k]) / nd;
        lastVariance_[lastRow_.patches[k]] = lastRow_.variance[k];
    }
}

nlohmann::json MalleyRowEstimator::report() const {
    nlohmann::json r;
    r["embree"] = RayScene::embreeVersion();
    r["triangles"] = rays_.triangleCount();
    r["bvh_build_s"] = rays_.buildSeconds();
    r["rays_per_receiver"] = options_.rays;
    r["seed"] = options_.seed;
    const int m = gridSide();
    if (options_.stratification == Stratification::Jittered) {
        r["stratification"] = "jittered " + std::to_string(m) + "x" + std::to_string(m) + " grid, serpentine order, " +
                              std::to_string(options_.rays - m * m) + " independent leftovers";
        r["sigma_estimate"] = "collapsed strata (pairs of neighbouring cells)";
    } else {
        r["stratification"] = "independent";
        r["sigma_estimate"] = "binomial p(1-p)/(N-1)";
    }
    const EyeStats eyes = eyeStats();
    r["origin_offset"] = eyes.maxOffset;  // the largest; per receiver: "eye"
    r["eye"] = eyes.json(rays_.scene().origin);
    const std::string w = eyes.warning("montecarlo", rays_.scene().origin);
    r["warnings"] = w.empty() ? std::vector<std::string>{} : std::vector<std::string>{w};
    r["rays_cast"] = raysCast_.load();
    return r;
}

EyeStats MalleyRowEstimator::eyeStats() const {
    const std::lock_guard<std::mutex> lock(eyeMutex_);
    return eyeStats_;
}

void assembleMonteCarloBlock(const Scene& scene, const std::vector<Receiver>& receivers,
                             std::span<const size_t> selected, const MalleyRowEstimator& estimator, int threads,
                             size_t firstRow, size_t rowCount, std::span<double> f, std::span<double> variance,
                             MonteCarloCounts& counts, const std::function<void(size_t, size_t)>& progress) {
    const size_t n = scene.patches.size();
    FF_CHECK(f.size(), ==, rowCount * n);
    FF_CHECK(variance.size(), ==, rowCount * n);
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    const size_t workers = std::max<size_t>(1, std::min<size_t>(threads > 0 ? size_t(threads) : hw, selected.size()));
    // Blocks bound the memory held by finished rows; rows are added in receiver order.
    const size_t block = std::max<size_t>(256, 64 * workers);
    std::vector<MalleyRow> rows(std::min(block, selected.size()));
    std::vector<MalleyRowEstimator::Scratch> scratch(workers);
    for (size_t begin = 0; begin < selected.size(); begin += block) {
        const size_t end = std::min(selected.size(), begin + block);
        std::atomic<size_t> next{begin};
        auto work = [&](size_t w) {
            for (;;) {
                const size_t k = next.fetch_add(1);
                if (k >= end) return;
                const size_t r = selected[k];  // its stream is its index among all receivers
                estimator.estimate(receivers[r].point, receivers[r].normal, uint64_t(r), scratch[w], rows[k - begin]);
            }
        };
        std::vector<std::thread> pool;
        for (size_t w = 1; w < workers; ++w) pool.emplace_back(work, w);
        work(0);
        for (auto& th : pool) th.join();
        for (size_t k = begin; k < end; ++k) {
            const MalleyRow& row = rows[k - begin];
            const double nd = double(row.rays);
            counts.rays += row.rays;
            counts.missed += row.missed;
            counts.backFaces += row.backFaces;
            for (const auto& [patch, weight] : receivers[selected[k]].uses) {
                const size_t i = size_t(patch);
                if (i < firstRow || i >= firstRow + rowCount) continue;
                const double w = weight / scene.patches[i].area;
                double* out = f.data() + (i - firstRow) * n;
                double* var = variance.data() + (i - firstRow) * n;
                for (size_t m = 0; m < row.patches.size(); ++m) {
                    out[row.patches[m]] += w * (double(row.hits[m]) / nd);
                    var[row.patches[m]] += w * w * row.variance[m];
                }
            }
        }
        if (progress) progress(end, selected.size());
    }
}

MonteCarloMatrix assembleMonteCarlo(const Scene& scene, const std::vector<Receiver>& receivers,
                                    const MalleyRowEstimator& estimator, int threads,
                                    const std::function<void(size_t, size_t)>& progress) {
    const size_t n = scene.patches.size();
    MonteCarloMatrix result{Matrix(n), Matrix(n)};
    std::vector<size_t> all(receivers.size());
    for (size_t r = 0; r < all.size(); ++r) all[r] = r;
    MonteCarloCounts counts;
    assembleMonteCarloBlock(scene, receivers, all, estimator, threads, 0, n, result.f.values, result.sigma.values,
                            counts, progress);
    result.rays = counts.rays;
    result.missed = counts.missed;
    result.backFaces = counts.backFaces;
    for (double& v : result.sigma.values) v = std::sqrt(v);
    return result;
}

}  // namespace ff
