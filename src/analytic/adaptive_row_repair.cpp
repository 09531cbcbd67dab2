// The adaptive integrator's row repair (docs/adaptive.md). An entry within its target can still leave
// a row above 1 + T, since the obstructed entries' errors share a sign (a shadow missed adds, none is
// invented); the rows that exceed 1 + kRowSlack·T (the true sum of any row is at most 1) get the
// obstructed pairs that hold most of their stated bounds recomputed to an eighth of their target, up
// to kRepairRounds times. The rows are judged from the matrix alone, so the result does not depend on
// the thread count. kRowSlack and kRowAim trade how near 1 the rows end against the pairs recomputed.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <mutex>
#include <unordered_map>
#include <utility>
#include <vector>

#include "analytic/adaptive_internal.h"
#include "analytic/adaptive_pair_store.h"
#include "core/coincidence.h"
#include "core/parallel_rows.h"

namespace ff::adaptive_detail {

namespace {

constexpr double kRowSlack = 0.75;
constexpr int kRepairRounds = 3;
constexpr double kRepairFactor = 0.125;
// A row whose excess a round of its chosen pairs did not cut by a tenth offers all its pairs from
// then on (the bounds do not tell where its error is: a furnished room's wall patch by a shelf has its
// largest error on a pair with a bound below half of the others'); once a round of all does not cut
// it by a tenth either it is left as it is: its error is not the refinement's (a feature the rules
// cannot see), and further rounds would only cost.
constexpr double kRepairProgress = 0.9;
constexpr double kRowAim = 0.4;
// Keys of the pairs a row offers: k for obstructed pair k, kOpen | (i·n + j) for an unobstructed one.
constexpr uint64_t kOpen = uint64_t(1) << 63;

// The rows' state between rounds and one round at a time.
class RowRepair {
public:
    RowRepair(const PairContext& ctx, const AdaptiveOptions& options, ObstructedPairs& obstructed, PairStore& store,
              AdaptiveStats& total, std::mutex& tallyMutex)
        : ctx_(ctx),
          options_(options),
          obstructed_(obstructed),
          store_(store),
          total_(total),
          tallyMutex_(tallyMutex),
          n_(ctx.scene.patches.size()),
          // In an enclosure (core/closed_solids.h) a row below 1 - kRowSlack·T is as wrong as one above
          // 1 + kRowSlack·T.
          enclosed_(ctx.solids && ctx.solids->enclosed()),
          lastExcess_(n_, std::numeric_limits<double>::infinity()),
          wholeRow_(n_, 0),
          rowPairs_(n_),
          rowPartners_(n_),
          separatedArea_(separatedAreas(ctx.scene)) {
        for (size_t r = 0; r < n_; ++r)
            if (ctx.scene.patches[r].obstruction) separatedArea_[r] = 0.0;
        const std::vector<ObstructedPair>& obstructedPairs = obstructed_.pairs;
        for (size_t k = 0; k < obstructedPairs.size(); ++k) {
            rowPairs_[obstructedPairs[k].i].push_back(uint32_t(k));
            rowPairs_[obstructedPairs[k].j].push_back(uint32_t(k));
            rowPartners_[obstructedPairs[k].i].push_back(obstructedPairs[k].j);
            rowPartners_[obstructedPairs[k].j].push_back(obstructedPairs[k].i);
        }
        for (auto& partners : rowPartners_) std::sort(partners.begin(), partners.end());
    }

    // Judges the rows, chooses their pairs and recomputes them; false when none was chosen.
    bool round() {
        const std::vector<uint8_t> off = rowsOff();
        std::vector<uint8_t> chosen(obstructed_.pairs.size(), 0);
        std::vector<uint64_t> chosenOpen;  // unobstructed pairs, as i·n + j
        for (size_t r = 0; r < n_; ++r)
            if (off[r]) choose(r, chosen, chosenOpen);
        std::vector<size_t> redo;
        for (size_t k = 0; k < obstructed_.pairs.size(); ++k) {
            if (chosen[k]) {
                obstructed_.share[k] *= kRepairFactor;
                redo.push_back(k);
            }
        }
        std::sort(chosenOpen.begin(), chosenOpen.end());
        chosenOpen.erase(std::unique(chosenOpen.begin(), chosenOpen.end()), chosenOpen.end());
        if (redo.empty() && chosenOpen.empty()) return false;
        total_.repairedPairs += redo.size() + chosenOpen.size();
        recompute(redo, chosenOpen);
        return true;
    }

private:
    // The rows to repair this round, from the matrix's row sums; updates lastExcess_ and wholeRow_.
    std::vector<uint8_t> rowsOff() {
        const double tolerance = options_.tolerance;
        const std::vector<double> sum = separatedRowSums();
        std::vector<uint8_t> off(n_, 0);
        for (size_t r = 0; r < n_; ++r) {
            if (!(separatedArea_[r] > 0.0)) continue;  // an obstruction, or a base its subsurfaces cover
            const double excess = std::max(sum[r] - 1.0, enclosed_ ? 1.0 - sum[r] : 0.0);
            const bool over = excess > kRowSlack * tolerance;
            const bool progressed = excess <= kRepairProgress * lastExcess_[r];
            if (over && !progressed && lastExcess_[r] > 0.0 && !wholeRow_[r]) wholeRow_[r] = 1;
            else if (!progressed) lastExcess_[r] = -1.0;  // never again
            off[r] = over && lastExcess_[r] > 0.0;
            if (off[r]) lastExcess_[r] = excess;
        }
        return off;
    }

    // The row sums of the matrix as it will be written: a subsurface (a window on its wall) replaces
    // its base where they overlap (core/coincidence.h), so the store's pairs, which hold the base's
    // whole polygon, count the window twice in every row that sees both: rows of a room with windows
    // would sum above 1 by their windows' share however exact the pairs. By the linear steps of
    // separateSubsurfaces on the sums alone: a base's column less its subsurfaces' (each subsurface's
    // entry left out of the other rows' sums), then a base's row as its area-weighted difference with
    // its direct subsurfaces' rows over its net area.
    std::vector<double> separatedRowSums() const {
        const auto& p = ctx_.scene.patches;
        auto insideBase = [&](size_t k) { return p[k].base >= 0 && !p[size_t(p[k].base)].obstruction; };
        std::vector<double> sum(n_, 0.0);
        store_.forEach([&](size_t i, size_t j, double v, double) {
            if (!insideBase(j)) sum[i] += v / p[i].area;
            if (!insideBase(i)) sum[j] += v / p[j].area;
        });
        if (ctx_.scene.coincidence.subsurfaces == 0) return sum;
        std::vector<double> separated = sum;
        for (size_t b = 0; b < n_; ++b) {
            if (p[b].subsurfaces.empty() || p[b].obstruction || !(separatedArea_[b] > 0.0)) continue;
            double g = p[b].area * sum[b];
            for (const int k : p[b].subsurfaces) g -= p[size_t(k)].area * sum[size_t(k)];
            separated[b] = g / separatedArea_[b];
        }
        return separated;
    }

    // Row r's pairs by stated bound, largest first, until they hold enough of the excess to bring it
    // to kRowAim·T once cut by kRepairFactor (the excess is taken to be spread over the bounds as it
    // is on the whole row); all of them where the excess is more than their bounds (errors beyond the
    // bounds: no bound tells which pairs hold them). In a round of all of a row's pairs its
    // unobstructed pairs are taken too: their errors can share a sign as well (an 18×18 cube with a
    // box at T = 1e-8: the corner patches' rows are high by the sum of unobstructed entries' errors,
    // each within its bound). Before that only the obstructed ones, which hold most rows' excess.
    void choose(size_t r, std::vector<uint8_t>& chosen, std::vector<uint64_t>& chosenOpen) const {
        const auto& p = ctx_.scene.patches;
        const double tolerance = options_.tolerance;
        const size_t n = n_;
        std::vector<std::pair<double, uint64_t>> byBound;  // key: k, or kOpen | (i·n + j)
        double stated = 0.0;
        for (uint32_t k : rowPairs_[r]) {
            const auto [i, j, slot] = obstructed_.pairs[k];
            const double b = store_.bound(i, j, slot) / p[r].area;
            byBound.emplace_back(b, k);
            stated += b;
        }
        const std::vector<uint32_t>& blocked = rowPartners_[r];
        for (size_t other = 0; other < n && wholeRow_[r]; ++other) {
            if (other == r || std::binary_search(blocked.begin(), blocked.end(), uint32_t(other))) continue;
            const size_t i = std::min(r, other), j = std::max(r, other);
            uint32_t slot = 0;
            if (!store_.find(i, j, slot)) continue;
            const double b = store_.bound(i, j, slot) / p[r].area;
            if (!(b > 0.0)) continue;
            byBound.emplace_back(b, kOpen | (uint64_t(i) * n + j));
            stated += b;
        }
        const double excess = lastExcess_[r];
        const double ratio = stated > 0.0 ? excess / stated : std::numeric_limits<double>::infinity();
        const double need = (excess - kRowAim * tolerance) / (std::min(ratio, 1.0) * (1.0 - kRepairFactor));
        std::sort(byBound.begin(), byBound.end(), [](const auto& a, const auto& b) {
            return a.first > b.first || (a.first == b.first && a.second < b.second);
        });
        double held = 0.0;
        for (const auto& [b, key] : byBound) {
            if (!wholeRow_[r] && ratio < 1.0 && held >= need) break;
            if (key & kOpen)
                chosenOpen.push_back(key & ~kOpen);
            else
                chosen[key] = 1;
            held += b;
        }
    }

    // The chosen obstructed pairs (their shares already cut), then the chosen unobstructed ones, each
    // to its cut share of the target, over threads.
    void recompute(const std::vector<size_t>& redo, const std::vector<uint64_t>& chosenOpen) {
        const auto& p = ctx_.scene.patches;
        const double tolerance = options_.tolerance;
        const size_t n = n_;
        forEachRowParallel(redo.size(), options_.threads, options_.progress, [&](size_t r) {
            solveObstructed(ctx_, tolerance, obstructed_, redo[r], store_, total_, tallyMutex_);
        });
        for (uint64_t key : chosenOpen)  // before the threads: no insertion there
            openShare_.try_emplace(key, kObstructedShare).first->second *= kRepairFactor;
        forEachRowParallel(chosenOpen.size(), options_.threads, nullptr, [&](size_t q) {
            const uint64_t key = chosenOpen[q];
            const size_t i = size_t(key / n), j = size_t(key % n);
            const bool front = facingOf(ctx_, i, j) == Facing::Front;
            AdaptiveStats row;
            const PairOutcome un = unobstructedPair(
                ctx_, i, j, front, openShare_.at(key) * tolerance * std::min(p[i].area, p[j].area), row);
            uint32_t slot = 0;
            store_.find(i, j, slot);
            store_.set(i, j, slot, un.g, un.bound);
        });
    }

    const PairContext& ctx_;
    const AdaptiveOptions& options_;
    ObstructedPairs& obstructed_;
    PairStore& store_;
    AdaptiveStats& total_;
    std::mutex& tallyMutex_;
    const size_t n_;
    const bool enclosed_;
    std::vector<double> lastExcess_;  // per row: its excess when last repaired (∞ before; -1: never again)
    std::vector<uint8_t> wholeRow_;   // per row: its next round takes all its pairs
    std::vector<std::vector<uint32_t>> rowPairs_, rowPartners_;  // obstructed pairs, their other patch
    std::vector<double> separatedArea_;  // per row: its net area (0: no row to judge)
    std::unordered_map<uint64_t, double> openShare_;  // unobstructed pairs' share of T, once repaired
};

}  // namespace

void repairRows(const PairContext& ctx, const AdaptiveOptions& options, ObstructedPairs& obstructed,
                PairStore& store, AdaptiveStats& total, std::mutex& tallyMutex) {
    RowRepair repair(ctx, options, obstructed, store, total, tallyMutex);
    for (int round = 0; round < kRepairRounds && !obstructed.pairs.empty(); ++round)
        if (!repair.round()) break;
}

}  // namespace ff::adaptive_detail
