#include "nodes/rsg/rsg_label.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <stdexcept>

namespace soma::rsg {

namespace {

double ratioTerm(double a, double b) {
    const double sum = a + b;
    return sum > 0.0 ? (a - b) * (a - b) / sum : 0.0;
}

/// k for a node named `cass<k>`, else -1.
long cassIndex(const nodes::ShapeGraph& g, std::uint32_t node) {
    if (g.nodeNames.size() <= node) return -1;
    const std::string& name = g.nodeNames[node];
    if (name.size() < 5 || name.compare(0, 4, "cass") != 0) return -1;
    char* end = nullptr;
    const long k = std::strtol(name.c_str() + 4, &end, 10);
    return (*end == '\0' && k >= 0) ? k : -1;
}

double distance(const io::Vec3f& a, const io::Vec3f& b) {
    const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}

/// `samples` values of `scale` at evenly spaced arc lengths along the polyline, both ends included.
std::vector<double> sampleAlong(const std::vector<double>& arc, const std::vector<double>& scale, std::size_t samples) {
    std::vector<double> out(samples);
    const double total = arc.back();
    std::size_t seg = 1;
    for (std::size_t i = 0; i < samples; ++i) {
        const double s = samples > 1 ? total * double(i) / double(samples - 1) : 0.5 * total;
        while (seg + 1 < arc.size() && arc[seg] < s) ++seg;
        const double span = arc[seg] - arc[seg - 1];
        const double t = span > 0.0 ? std::clamp((s - arc[seg - 1]) / span, 0.0, 1.0) : 0.0;
        out[i] = scale[seg - 1] + t * (scale[seg] - scale[seg - 1]);
    }
    return out;
}

} // namespace

double pathDissimilarity(const SymmetryPath& a, const SymmetryPath& b, double alpha, bool reversed) {
    if (a.scale.size() != b.scale.size())
        throw std::invalid_argument(
            fmt::format("paths sampled at {} and {} points cannot be compared", a.scale.size(), b.scale.size()));
    const std::size_t n = a.scale.size();
    double d = 0.0;
    for (std::size_t i = 0; i < n; ++i) d += ratioTerm(a.scale[i], b.scale[reversed ? n - 1 - i : i]);
    return d + alpha * ratioTerm(a.length, b.length);
}

std::vector<SymmetryPath> symmetryPaths(const nodes::ShapeGraph& g, std::size_t samples) {
    if (samples < 1) throw std::invalid_argument("equation (4) needs at least one sample per path");
    auto scales = g.nodeScalars.find("scale");
    if (scales == g.nodeScalars.end() || scales->second.size() != g.nodes.size())
        throw std::invalid_argument("the graph has no per-node 'scale' (SMAPT, m): build it with rsg.build");
    std::vector<SymmetryPath> out;
    for (std::size_t p = 0; p < g.polylines.size(); ++p) {
        const auto& line = g.polylines[p];
        const std::string name = p < g.polylineNames.size() ? g.polylineNames[p] : fmt::format("#{}", p);
        if (line.size() < 2) throw std::invalid_argument(fmt::format("polyline {} has fewer than 2 nodes", name));
        const long from = cassIndex(g, line.front()), to = cassIndex(g, line.back());
        if (from < 0 || to < 0)
            throw std::invalid_argument(fmt::format("polyline {} does not start and end at nodes named cass<k>", name));
        std::vector<double> arc{0.0}, scale{scales->second[line[0]]};
        for (std::size_t k = 1; k < line.size(); ++k) {
            arc.push_back(arc.back() + distance(g.nodes[line[k - 1]], g.nodes[line[k]]));
            scale.push_back(scales->second[line[k]]);
        }
        out.push_back({std::size_t(from), std::size_t(to), sampleAlong(arc, scale, samples), arc.back()});
    }
    return out;
}

std::vector<PointLabel> labelByPathVoting(const std::vector<SymmetryPath>& templatePaths,
                                          const std::vector<std::string>& templateLabels,
                                          const std::vector<SymmetryPath>& paths, std::size_t pointCount,
                                          const LabelSettings& settings) {
    struct Tally {
        std::size_t votes = 0;
        double dissimilarity = 0.0; ///< summed over the votes: breaks ties toward nearer paths
    };
    std::vector<std::map<std::string, Tally>> counters(pointCount);
    auto labelOf = [&](std::size_t k) { return k < templateLabels.size() ? templateLabels[k] : std::string(); };
    auto vote = [&](std::size_t point, const std::string& label, double d) {
        if (label.empty()) return;
        if (point >= pointCount)
            throw std::invalid_argument(
                fmt::format("a path ends at point {}, but there are {} points", point, pointCount));
        Tally& t = counters[point][label];
        ++t.votes;
        t.dissimilarity += d;
    };
    for (const SymmetryPath& path : paths) {
        double best = std::numeric_limits<double>::infinity();
        const SymmetryPath* nearest = nullptr;
        bool reversed = false;
        for (const SymmetryPath& candidate : templatePaths)
            for (bool rev : {false, true}) {
                const double d = pathDissimilarity(path, candidate, settings.lengthWeight, rev);
                if (d < best) best = d, nearest = &candidate, reversed = rev;
            }
        if (!nearest) continue;
        // The ends correspond in the orientation that matched: reversed pairs our start with its end.
        vote(path.from, labelOf(reversed ? nearest->to : nearest->from), best);
        vote(path.to, labelOf(reversed ? nearest->from : nearest->to), best);
    }
    std::vector<PointLabel> out(pointCount);
    for (std::size_t i = 0; i < pointCount; ++i) {
        const Tally* top = nullptr;
        for (const auto& [label, tally] : counters[i]) {
            out[i].votes += tally.votes;
            if (!top || tally.votes > top->votes ||
                (tally.votes == top->votes && tally.dissimilarity < top->dissimilarity)) {
                top = &tally;
                out[i].label = label;
            }
        }
        if (top) out[i].confidence = double(top->votes) / double(out[i].votes);
    }
    return out;
}

} // namespace soma::rsg
