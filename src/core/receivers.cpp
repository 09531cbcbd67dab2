#include "core/receivers.h"

#include <algorithm>
#include <map>
#include <tuple>

#include "core/error.h"
#include "core/quadrature.h"

namespace ff {

std::string ReceiverRule::describe() const {
    switch (kind) {
        case Vertices: return "vertices";
        case Centroid: return "centroid";
        case Gauss: return "gauss:" + std::to_string(order);
    }
    return "?";
}

ReceiverRule parseReceiverRule(const std::string& text) {
    ReceiverRule r;
    if (text == "vertices") {
        r.kind = ReceiverRule::Vertices;
    } else if (text == "centroid") {
        r.kind = ReceiverRule::Centroid;
    } else if (text.rfind("gauss:", 0) == 0) {
        r.kind = ReceiverRule::Gauss;
        size_t used = 0;
        int k = 0;
        try {
            k = std::stoi(text.substr(6), &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != text.size() - 6 || k < 1 || k > 16)
            throw InputError::ofParameter("receiver rule", "gauss:K needs an integer K from 1 to 16, got '" + text + "'");
        r.order = k;
    } else {
        throw InputError::ofParameter("receiver rule", "expected vertices, centroid or gauss:K, got '" + text + "'");
    }
    return r;
}

std::vector<Receiver> makeReceivers(const Scene& scene, const ReceiverRule& rule) {
    std::vector<Receiver> out;
    const auto& patches = scene.patches;
    if (rule.kind == ReceiverRule::Centroid) {
        for (size_t i = 0; i < patches.size(); ++i)
            out.push_back({patches[i].centroid, patches[i].normal, {{int(i), patches[i].area}}});
    } else if (rule.kind == ReceiverRule::Gauss) {
        std::vector<AreaSample> samples;
        for (size_t i = 0; i < patches.size(); ++i) {
            samples.clear();
            polygonQuadrature(patches[i].vertices, patches[i].normal, rule.order, samples);
            for (const AreaSample& s : samples) out.push_back({s.point, patches[i].normal, {{int(i), s.weight}}});
        }
    } else {
        // Shared only between patches whose normals are bitwise equal (coplanar neighbours): a corner
        // of a room is three receivers, one per wall.
        std::map<std::tuple<int, double, double, double>, size_t> index;
        for (size_t i = 0; i < patches.size(); ++i) {
            const Patch& p = patches[i];
            const double w = p.area / double(p.vertices.size());
            for (size_t k = 0; k < p.vertices.size(); ++k) {
                const int id = k < p.vertexIds.size() ? p.vertexIds[k] : -1;
                const auto key = std::make_tuple(id, p.normal.x, p.normal.y, p.normal.z);
                auto it = id >= 0 ? index.find(key) : index.end();
                if (it == index.end()) {
                    out.push_back({p.vertices[k], p.normal, {}});
                    if (id >= 0) index.emplace(key, out.size() - 1);
                    it = id >= 0 ? index.find(key) : index.end();
                }
                Receiver& r = it != index.end() ? out[it->second] : out.back();
                r.uses.push_back({int(i), w});
            }
        }
        // A vertex on the edge where walls meet has those walls in its tangent plane: seen edge-on, they
        // would vanish from its row. Each vertex receiver moves 1e-3 of the way to the mean centroid of
        // the patches it serves (zero for an interior vertex of a flat subdivided wall), the limit value
        // that the vertex rule is meant to sample.
        for (Receiver& r : out) {
            Vec3 mean{0.0};
            for (const auto& use : r.uses) mean += patches[size_t(use.first)].centroid;
            mean /= double(r.uses.size());
            Vec3 toward = mean - r.point;
            toward -= dot(toward, r.normal) * r.normal;  // stay in the patch's plane
            r.point += kVertexNudge * toward;
        }
    }
    return out;
}

std::vector<size_t> parseIndexList(const std::string& text, const std::string& option) {
    const auto bad = [&](const std::string& why) {
        return InputError(option, 0, "expected indices and ranges like 0,5,10-12, got '" + text + "': " + why);
    };
    const auto number = [&](const std::string& item) {
        if (item.empty() || item.size() > 12 || item.find_first_not_of("0123456789") != std::string::npos)
            throw bad("'" + item + "' is not a non-negative integer");
        return size_t(std::stoull(item));
    };
    std::vector<size_t> out;
    size_t start = 0;
    while (start <= text.size()) {
        const size_t comma = std::min(text.find(',', start), text.size());
        const std::string item = text.substr(start, comma - start);
        const size_t dash = item.find('-');
        if (dash == std::string::npos) {
            out.push_back(number(item));
        } else {
            const size_t lo = number(item.substr(0, dash)), hi = number(item.substr(dash + 1));
            if (hi < lo) throw bad("range " + item + " runs backwards");
            if (hi - lo >= 10'000'000) throw bad("range " + item + " is too long");
            for (size_t k = lo; k <= hi; ++k) out.push_back(k);
        }
        start = comma + 1;
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

}  // namespace ff
