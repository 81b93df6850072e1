#include "nodes/values/graph_value.h"

#include "graph/hash.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace soma::nodes {

namespace fs = std::filesystem;

std::uint32_t ShapeGraph::addNode(const io::Vec3f& position, const std::string& name) {
    if (!name.empty() && nodeNames.size() < nodes.size()) nodeNames.resize(nodes.size());
    nodes.push_back(position);
    if (!nodeNames.empty() || !name.empty()) nodeNames.push_back(name);
    for (auto& [key, values] : nodeScalars) values.resize(nodes.size(), 0.0f);
    return static_cast<std::uint32_t>(nodes.size() - 1);
}

void ShapeGraph::addPolyline(std::vector<std::uint32_t> nodeIndices, const std::string& name) {
    if (!name.empty() && polylineNames.size() < polylines.size()) polylineNames.resize(polylines.size());
    polylines.push_back(std::move(nodeIndices));
    if (!polylineNames.empty() || !name.empty()) polylineNames.push_back(name);
}

std::size_t ShapeGraph::edgeCount() const {
    std::size_t edges = 0;
    for (const auto& line : polylines) edges += line.size() - 1;
    return edges;
}

long ShapeGraph::findNode(const std::string& name) const {
    for (std::size_t i = 0; i < nodeNames.size(); ++i)
        if (nodeNames[i] == name) return static_cast<long>(i);
    return -1;
}

static bool hasSpace(const std::string& s) { return s.find_first_of(" \t\r\n") != std::string::npos; }

void ShapeGraph::validate() const {
    auto fail = [](const std::string& what) { throw std::invalid_argument("Graph: " + what); };
    if (!nodeNames.empty() && nodeNames.size() != nodes.size()) fail("one name per node expected");
    if (!polylineNames.empty() && polylineNames.size() != polylines.size()) fail("one name per polyline expected");
    for (const auto& name : nodeNames)
        if (hasSpace(name)) fail("node name '" + name + "' holds whitespace");
    for (const auto& name : polylineNames)
        if (hasSpace(name)) fail("polyline name '" + name + "' holds whitespace");
    for (const auto& [name, values] : nodeScalars)
        if (values.size() != nodes.size() || name.empty() || hasSpace(name)) fail("bad node scalar '" + name + "'");
    for (std::size_t p = 0; p < polylines.size(); ++p) {
        if (polylines[p].size() < 2) fail(fmt::format("polyline {} has fewer than 2 nodes", p));
        for (auto i : polylines[p])
            if (i >= nodes.size()) fail(fmt::format("polyline {} names node {} of {}", p, i, nodes.size()));
    }
}

void writeGraphPly(const fs::path& file, const ShapeGraph& g) {
    g.validate();
    std::ostringstream out;
    out << "ply\nformat ascii 1.0\ncomment soma Graph\n";
    for (std::size_t i = 0; i < g.nodeNames.size(); ++i)
        if (!g.nodeNames[i].empty()) out << "comment node_name " << i << ' ' << g.nodeNames[i] << '\n';
    for (std::size_t i = 0; i < g.polylineNames.size(); ++i)
        if (!g.polylineNames[i].empty()) out << "comment polyline_name " << i << ' ' << g.polylineNames[i] << '\n';
    out << "element vertex " << g.nodes.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
    for (const auto& [name, values] : g.nodeScalars) out << "property float " << name << '\n';
    out << "element edge " << g.edgeCount()
        << "\nproperty int vertex1\nproperty int vertex2\nproperty int polyline\nend_header\n";
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
        out << fmt::format("{} {} {}", g.nodes[i][0], g.nodes[i][1], g.nodes[i][2]);
        for (const auto& [name, values] : g.nodeScalars) out << ' ' << fmt::format("{}", values[i]);
        out << '\n';
    }
    for (std::size_t p = 0; p < g.polylines.size(); ++p)
        for (std::size_t k = 0; k + 1 < g.polylines[p].size(); ++k)
            out << g.polylines[p][k] << ' ' << g.polylines[p][k + 1] << ' ' << p << '\n';
    std::ofstream f(file, std::ios::binary);
    f << out.str();
    if (!f.flush()) throw std::runtime_error("cannot write " + file.string());
}

ShapeGraph readGraphPly(const fs::path& file) {
    std::ifstream in(file);
    std::size_t lineNo = 0;
    auto fail = [&](const std::string& what) {
        throw graph::ValueLoadError(fmt::format("{}:{}: {}", file.string(), lineNo, what));
    };
    if (!in) fail("cannot open");
    std::string line;
    auto next = [&]() -> std::istringstream {
        if (!std::getline(in, line)) fail("unexpected end of file");
        ++lineNo;
        return std::istringstream(line);
    };
    if (next().str() != "ply") fail("not a PLY file");
    ShapeGraph g;
    std::size_t vertexCount = 0, edgeCount = 0;
    std::vector<std::string> scalarNames;
    std::vector<std::pair<std::size_t, std::string>> nodeNames, lineNames;
    std::string element;
    for (;;) {
        auto words = next();
        std::string key;
        words >> key;
        if (key == "end_header") break;
        if (key == "format") {
            std::string format;
            words >> format;
            if (format != "ascii") fail("only ASCII graph PLY files are read");
        } else if (key == "comment") {
            std::string kind, name;
            std::size_t index = 0;
            words >> kind >> index >> name;
            if (kind == "node_name") nodeNames.emplace_back(index, name);
            if (kind == "polyline_name") lineNames.emplace_back(index, name);
        } else if (key == "element") {
            words >> element;
            (element == "vertex" ? vertexCount : edgeCount) = 0;
            if (element == "vertex")
                words >> vertexCount;
            else if (element == "edge")
                words >> edgeCount;
            else
                fail("unexpected element '" + element + "'");
        } else if (key == "property" && element == "vertex") {
            std::string type, name;
            words >> type >> name;
            if (name != "x" && name != "y" && name != "z") scalarNames.push_back(name);
        }
    }
    for (std::size_t i = 0; i < vertexCount; ++i) {
        auto words = next();
        io::Vec3f p{};
        if (!(words >> p[0] >> p[1] >> p[2])) fail("bad vertex");
        g.nodes.push_back(p);
        for (const auto& name : scalarNames) {
            float v = 0;
            if (!(words >> v)) fail("bad vertex property " + name);
            g.nodeScalars[name].push_back(v);
        }
    }
    long current = -1;
    for (std::size_t i = 0; i < edgeCount; ++i) {
        auto words = next();
        long a = 0, b = 0, p = 0;
        if (!(words >> a >> b >> p) || a < 0 || b < 0 || p < 0) fail("bad edge");
        if (std::size_t(std::max(a, b)) >= vertexCount) fail("edge names a missing vertex");
        if (p != current || g.polylines.back().back() != std::uint32_t(a)) {
            if (p != current + 1) fail("edges out of polyline order");
            g.polylines.push_back({std::uint32_t(a)});
            current = p;
        }
        g.polylines.back().push_back(std::uint32_t(b));
    }
    if (!nodeNames.empty()) g.nodeNames.resize(g.nodes.size());
    for (auto& [i, name] : nodeNames)
        if (i < g.nodeNames.size()) g.nodeNames[i] = name;
    if (!lineNames.empty()) g.polylineNames.resize(g.polylines.size());
    for (auto& [i, name] : lineNames)
        if (i < g.polylineNames.size()) g.polylineNames[i] = name;
    try {
        g.validate();
    } catch (const std::exception& e) {
        fail(e.what());
    }
    return g;
}

GraphValue::GraphValue(ShapeGraph graph) : graph_(std::move(graph)) { graph_.validate(); }

graph::Hash128 GraphValue::contentHash() const {
    graph::Hasher h;
    h.field(std::uint64_t(graph_.nodes.size())).bytes(graph_.nodes.data(), graph_.nodes.size() * sizeof(io::Vec3f));
    for (const auto& name : graph_.nodeNames) h.field(name);
    for (const auto& [name, values] : graph_.nodeScalars)
        h.field(name).bytes(values.data(), values.size() * sizeof(float));
    for (const auto& line : graph_.polylines)
        h.field(std::uint64_t(line.size())).bytes(line.data(), line.size() * sizeof(std::uint32_t));
    for (const auto& name : graph_.polylineNames) h.field(name);
    return h.digest();
}

std::size_t GraphValue::byteSize() const {
    std::size_t bytes = sizeof(*this) + graph_.nodes.size() * (sizeof(io::Vec3f) + 16 + 4 * graph_.nodeScalars.size());
    for (const auto& line : graph_.polylines) bytes += line.size() * sizeof(std::uint32_t) + 32;
    return bytes;
}

std::string GraphValue::summary() const {
    return fmt::format("{} nodes, {} polylines, {} edges", graph_.nodes.size(), graph_.polylines.size(),
                       graph_.edgeCount());
}

graph::ValueType graphValueType() {
    return graph::oneFileValueType<GraphValue>(
        "nodes joined by polylines (skeleton, stick figure, symmetry graph), metres; ASCII PLY with edges", ".ply",
        [](const GraphValue& value, const fs::path& file) { writeGraphPly(file, value.graph()); },
        [](const fs::path& file) { return std::make_shared<GraphValue>(readGraphPly(file)); });
}

} // namespace soma::nodes
