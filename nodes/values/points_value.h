#pragma once
/// \file points_value.h
/// \brief The Points port value: salient points (CASS and the like) with named descriptor
/// columns (intensity, scale, sphericity, ...) and an optional label per point. On disk,
/// `<stem>.ply` (ASCII PLY vertices with one double property per column and an int `label`
/// index, the label names in comments, so Blender and MeshLab show them) and `<stem>.csv`
/// (`x [m],y [m],z [m],<columns...>[,label]`), which is what load reads back.

#include "graph/value.h"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace soma::nodes {

struct SalientPoints {
    std::vector<std::array<double, 3>> positions; ///< metres
    std::vector<std::string> columnNames;         ///< e.g. "intensity", "scale" (m), "sphericity"
    std::vector<std::vector<double>> columns;     ///< columns[c][i]: one value per point
    std::vector<std::string> labels;              ///< empty, or one per point ("" = unlabelled)

    std::size_t size() const { return positions.size(); }
    /// Adds a column (one value per point); throws std::invalid_argument on a bad size or name.
    void addColumn(const std::string& name, std::vector<double> values);
    /// The column named `name`, or nullptr.
    const std::vector<double>* column(const std::string& name) const;
    /// Throws std::invalid_argument for mismatched sizes, duplicate or unusable names
    /// (whitespace, commas), or labels with whitespace or commas.
    void validate() const;
};

void writePointsCsv(const std::filesystem::path& file, const SalientPoints& points);
void writePointsPly(const std::filesystem::path& file, const SalientPoints& points);
/// Reads what writePointsCsv wrote; throws graph::ValueLoadError naming the file and line.
SalientPoints readPointsCsv(const std::filesystem::path& file);

class PointsValue : public graph::NamedValue<PointsValue> {
public:
    static constexpr const char* kTypeName = "Points";
    explicit PointsValue(SalientPoints points);
    const SalientPoints& points() const { return points_; }

    graph::Hash128 contentHash() const override;
    std::size_t byteSize() const override;
    std::string summary() const override;

private:
    SalientPoints points_;
};

graph::ValueType pointsValueType();

} // namespace soma::nodes
