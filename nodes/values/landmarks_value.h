#pragma once
/// \file landmarks_value.h
/// \brief The Landmarks port value: named 3D points (metres, z up) with where each came from.
/// On disk: `<stem>.csv` (`name,x [m],y [m],z [m],source`) and `<stem>.json` (the same as
/// {"landmarks": [{"name", "position": [x, y, z], "source"}]}); load reads the CSV.

#include "graph/value.h"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace soma::nodes {

/// Fitted: carried from a body template fitted to the scan (fit.body).
enum class LandmarkSource { Marker, Automatic, Manual, Truth, Fitted };
const char* landmarkSourceName(LandmarkSource source);       ///< "marker", "automatic", "manual", "truth", "fitted"
LandmarkSource parseLandmarkSource(const std::string& name); ///< throws std::invalid_argument

struct NamedPoint {
    std::string name;
    std::array<double, 3> position{}; ///< metres
    LandmarkSource source = LandmarkSource::Automatic;
};

class LandmarksValue : public graph::NamedValue<LandmarksValue> {
public:
    static constexpr const char* kTypeName = "Landmarks";
    explicit LandmarksValue(std::vector<NamedPoint> points) : points_(std::move(points)) {}
    const std::vector<NamedPoint>& points() const { return points_; }
    const NamedPoint* find(const std::string& name) const;

    graph::Hash128 contentHash() const override;
    std::size_t byteSize() const override;
    std::string summary() const override;

private:
    std::vector<NamedPoint> points_;
};

/// `name,x [m],y [m],z [m],source`, exact to the last bit (what writeLandmarksCsv writes).
std::string landmarksCsv(const std::vector<NamedPoint>& points);
void writeLandmarksCsv(const std::filesystem::path& file, const std::vector<NamedPoint>& points);
std::string landmarksJson(const std::vector<NamedPoint>& points);
/// Throws graph::ValueLoadError "file:line: message" on a malformed file.
std::vector<NamedPoint> readLandmarksCsv(const std::filesystem::path& file);

graph::ValueType landmarksValueType();

} // namespace soma::nodes
