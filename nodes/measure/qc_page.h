#pragma once
/// \file qc_page.h
/// \brief One subject's quality-control page: a self-contained HTML file (pictures inline as
/// PNG, plots as SVG, no scripts, nothing fetched) with the verdict and every reason first, the
/// segmented body from the front and the side with the trunk axis and its levels, the surface
/// a remesh invented to fill holes in its own colour, each measurement with its flag and reason,
/// the remesh's fidelity, Table 1 when measured, and the profile plot.

#include "io/mesh.h"
#include "nodes/values/table_value.h"

#include <string>

namespace soma::measure {

struct QcInputs {
    std::string title;                       ///< what the page is of (pipeline, scan)
    const io::Mesh* body = nullptr;          ///< segment.body's labelled mesh (required)
    const nodes::Table* frame = nullptr;     ///< segment.body's frame (required)
    const nodes::Table* summary = nullptr;   ///< measure.trunk_profiles' summary, or null
    const nodes::Table* quality = nullptr;   ///< remesh.*'s quality, or null
    const nodes::Table* details = nullptr;   ///< measure.standard's details, or null
    const nodes::Table* scanFrame = nullptr; ///< acquire.file's frame (file, units, up and why), or null
    std::string profileSvg;                  ///< measure.trunk_profiles' plot, or empty
    int viewHeight = 560;                    ///< pixels of each body picture
};

/// The rows of the measurements table: one per numeric summary column.
struct QcMeasurement {
    std::string name, unit, value; ///< value as printed ("missing" when NaN)
    std::string flag;              ///< "ok", "implausible" or "missing"
    std::string reason;            ///< the plausibility reasons of this column, "; "-joined
};

/// \brief Each numeric column of `summary` (bar `reliable`) with its flag and reason: a column named
/// in `implausible` is flagged, and the `issues` entries that start with its name are its reasons.
/// \param summary measure.trunk_profiles' one-row summary
/// \throw std::out_of_range when a column has no row; std::invalid_argument when `issues` or
///        `implausible` holds numbers
std::vector<QcMeasurement> qcMeasurements(const nodes::Table& summary);

/// @brief The page's HTML.
/// @param inputs the body and frame (required), the optional tables and plot, the picture height
/// @throw std::invalid_argument without a body or frame, or for a frame table of another node
/// @throw std::out_of_range for a frame table without one of its columns (frameFromTable)
std::string qcPageHtml(const QcInputs& inputs);

} // namespace soma::measure
