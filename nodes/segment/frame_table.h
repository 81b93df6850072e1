#pragma once
/// \file frame_table.h
/// \brief segment.body's trunk frame as a one-row Table, the form it travels on ports in.

#include "nodes/segment/body_segmentation.h"
#include "nodes/values/table_value.h"

namespace soma::segment {

/// \brief One row: origin_{x,y,z}, axis_*, anterior_*, left_* (m, unit vectors), crotch, axilla,
/// shoulder, neck (m along the axis), lateral_half_width, stature (m), reliable (1/0), issues.
/// \param body a segmentation (segmentBody)
nodes::Table frameTable(const BodySegmentation& body);
/// \brief The trunk frame a frameTable holds (axis, anterior and left renormalised).
/// Throws std::out_of_range / std::invalid_argument for a table that is not a frame table.
/// \param table a frameTable
/// \throw std::invalid_argument for a table without exactly one row, or a text column where a
///        number is expected
/// \throw std::out_of_range for a missing column
TrunkFrame frameFromTable(const nodes::Table& table);
/// \brief Whether the frame table's `reliable` is 1.
/// \param table a frameTable
/// \return false also when the table has no `reliable` column
/// \throw std::invalid_argument when `reliable` holds text; std::out_of_range when it is empty
bool frameReliable(const nodes::Table& table);
/// \brief The frame table's `issues` text ("; " between issues).
/// \param table a frameTable
/// \return "" when the table has no `issues` column
/// \throw std::invalid_argument when `issues` holds numbers; std::out_of_range when it is empty
std::string frameIssues(const nodes::Table& table);

/// \brief The floor height (m, z of the floor plane at x = y = 0) from clean.scan's removal report: its
/// `floor` row's note reads "plane z = Z m, tilt T deg". NaN when the report says no floor was
/// found or has no floor row (floor removal off). Throws std::invalid_argument, naming what was
/// expected, for a table without `step` and `note` columns or a floor note in another form.
/// \param report clean.scan's removal report
/// \return the floor's z, metres, or NaN
/// \throw std::invalid_argument as said; also when `step` or `note` holds numbers
double floorHeightFromCleanReport(const nodes::Table& report);

} // namespace soma::segment
