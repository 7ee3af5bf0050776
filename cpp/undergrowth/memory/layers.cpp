#include "undergrowth/memory/layers.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

namespace undergrowth::memory {
namespace {

using Getter = std::function<float(const GridMap&, Index)>;

const std::vector<std::pair<std::string, Getter>>& Getters() {
    static const std::vector<std::pair<std::string, Getter>> getters = {
        {"elevation", [](const GridMap& m, Index i) { return m.At(i).ground.elevation; }},
        {"slope", [](const GridMap& m, Index i) { return m.At(i).ground.slope; }},
        {"roughness", [](const GridMap& m, Index i) { return m.At(i).ground.roughness; }},
        {"rating", [](const GridMap& m, Index i) { return m.Summary(i).rating; }},
        {"critical",
         [](const GridMap& m, Index i) { return IsCritical(m.Summary(i).type) ? 1.0F : 0.0F; }},
        {"obstacle",
         [](const GridMap& m, Index i) { return static_cast<float>(m.Summary(i).type); }},
        {"vegetation", [](const GridMap& m, Index i) { return m.Summary(i).vegetation; }},
        {"permeability", [](const GridMap& m, Index i) { return m.Summary(i).permeability; }},
        {"top", [](const GridMap& m, Index i) { return m.Summary(i).top; }},
        {"object",
         [](const GridMap& m, Index i) {
             const std::int32_t o = m.Summary(i).object;
             return o < 0 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(o);
         }},
        {"known", [](const GridMap& m, Index i) { return m.At(i).Known() ? 1.0F : 0.0F; }},
        {"ground",
         [](const GridMap& m, Index i) { return m.At(i).ground.scans > 0 ? 1.0F : 0.0F; }},
        {"kinds", [](const GridMap& m, Index i) { return static_cast<float>(m.Kinds(i)); }},
    };
    return getters;
}

}  // namespace

const std::vector<std::string>& LayerNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const auto& g : Getters()) n.push_back(g.first);
        return n;
    }();
    return names;
}

void Layer(const GridMap& map, const std::string& name, float* out) {
    const Getter* getter = nullptr;
    for (const auto& g : Getters()) {
        if (g.first == name) getter = &g.second;
    }
    if (getter == nullptr) throw std::invalid_argument("layer: unknown name '" + name + "'");
    const int n = map.Size();
    const bool always = name == "known";
    for (int r = 0; r < n; ++r) {
        for (int c = 0; c < n; ++c) {
            const Index idx{r, c};
            float v = std::numeric_limits<float>::quiet_NaN();
            if (always || map.At(idx).Known()) v = (*getter)(map, idx);
            out[static_cast<std::size_t>(r) * n + c] = v;
        }
    }
}

void Occupancy(const GridMap& map, std::int8_t* out) {
    const int n = map.Size();
    for (int r = 0; r < n; ++r) {
        for (int c = 0; c < n; ++c) {
            const FieldSummary f = map.Summary({r, c});
            std::int8_t v = -1;
            if (f.known) {
                v = IsCritical(f.type) ? 100
                                       : static_cast<std::int8_t>(std::lround(99.0F * f.rating));
            }
            out[static_cast<std::size_t>(r) * n + c] = v;
        }
    }
}

}  // namespace undergrowth::memory
