#pragma once
/// \file body_frame.h
/// \brief Guessing a body scan's up axis and length unit from its shape, for files that do not
/// say (most exports do not: OBJ, STL and OFF carry neither).
///
/// Up axis: a standing body's surface is spread along its height far more than across it, even
/// in a T-pose, where the arm span equals the stature but the arms hold a small share of the
/// area (the area-weighted spread along the span is about half that along the height). So the
/// up axis is the file axis with the largest area-weighted standard deviation of the surface
/// (points weigh one each in a point cloud). Its sign: the trunk, head and arms put the centre of
/// the surface above mid-height (56-60% of the stature on the bodies we checked); the end slabs
/// (4% of the extent at each end) are left out of that centroid so that a floor or turntable
/// under the feet, which can outweigh the body, does not pull it down.
/// Units: the body's extent along its up axis, read in each unit, must be a human stature
/// (0.3-2.6 m); the four candidate ranges do not overlap, so at most one fits.
/// Neither guess knows a lying or sitting subject: later steps (segmentation) flag those.

#include "io/mesh.h"

#include <string>

namespace soma::io {

enum class LengthUnit;
enum class UpAxis;

/// @brief The file axis that points up, from the shape of a standing body.
/// @param mesh   the file's coordinates as read (any unit, not yet rotated)
/// @param reason receives how the guess was made, with its margins, when not null
/// @param confident receives false when the margins are thin (axes within 15% of each other, or
///        the centroid within 1% of mid-height): the caller should warn
/// @throw MeshIoError for a mesh without vertices or of zero extent
UpAxis guessUpAxis(const Mesh& mesh, std::string* reason = nullptr, bool* confident = nullptr);

/// @brief The length unit that makes `extent` (the body's height in the file's numbers) a human
/// stature of 0.3-2.6 m.
/// @param extent height along the up axis, in the file's units
/// @param path   names the file in the error
/// @param reason receives the guess and the stature it gives, when not null
/// @throw MeshIoError when no unit fits, saying what each would give
LengthUnit guessLengthUnit(double extent, const std::string& path, std::string* reason = nullptr);

/// The extent of `mesh` along file axis `up` (the signed axes count as their axis), file units.
double extentAlong(const Mesh& mesh, UpAxis up);

} // namespace soma::io
