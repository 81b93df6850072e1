#pragma once
/// \file graph_value.h
/// \brief The Graph port value: nodes in space joined by polylines (curve skeletons, stick
/// figures, radial-symmetry graphs). On disk an ASCII PLY with a `vertex` element (x, y, z and
/// one float property per node scalar) and an `edge` element (vertex1, vertex2, polyline), so
/// Blender and MeshLab show it as a wire; node and polyline names travel as PLY comments.

#include "graph/value.h"
#include "io/mesh.h"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace soma::nodes {

struct ShapeGraph {
    std::vector<io::Vec3f> nodes;                          ///< metres, z up
    std::vector<std::string> nodeNames;                    ///< empty, or one per node ("" = unnamed)
    std::map<std::string, std::vector<float>> nodeScalars; ///< named per-node values (radius m, ...)
    std::vector<std::vector<std::uint32_t>> polylines;     ///< node indices, at least 2 each
    std::vector<std::string> polylineNames;                ///< empty, or one per polyline

    std::uint32_t addNode(const io::Vec3f& position, const std::string& name = {});
    void addPolyline(std::vector<std::uint32_t> nodeIndices, const std::string& name = {});
    std::size_t edgeCount() const;
    /// Index of the node named `name`, or -1.
    long findNode(const std::string& name) const;
    /// Throws std::invalid_argument for an index out of range, a polyline of fewer than 2
    /// nodes, a name with whitespace, or attribute arrays of the wrong length.
    void validate() const;
};

void writeGraphPly(const std::filesystem::path& file, const ShapeGraph& graph);
/// Reads what writeGraphPly wrote; throws graph::ValueLoadError naming the file and line.
ShapeGraph readGraphPly(const std::filesystem::path& file);

class GraphValue : public graph::NamedValue<GraphValue> {
public:
    static constexpr const char* kTypeName = "Graph";
    explicit GraphValue(ShapeGraph graph);
    const ShapeGraph& graph() const { return graph_; }

    graph::Hash128 contentHash() const override;
    std::size_t byteSize() const override;
    std::string summary() const override;

private:
    ShapeGraph graph_;
};

graph::ValueType graphValueType();

} // namespace soma::nodes
