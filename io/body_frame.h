#pragma once
/// \file body_frame.h
/// \brief Guessing a body scan's up axis and length unit from its shape, for files that do not
/// say (most exports do not: OBJ, STL and OFF carry neither).
///
/// Up axis: a standing body's surface is spread along its height far more than across it, even
/// in a T-pose, where the arm span equals the stature but the arms hold a small share of the
/// area (the area-weighted spread along the span is about half that along the height). So the
/// up axis is the file axis with the largest area-weighted standard deviation of the surface
/// (points weigh one each in a point cloud). Its sign, first by the feet: the end whose slab
/// (1.5% of the extent) has the larger footprint (area of the convex hull across the axis) is
/// the floor, when one footprint is at least 1.5 times the other (two feet on the floor span far
/// more than the crown of the head). Where the footprints are alike, by the centroid: the trunk,
/// head and arms put the centre of the surface above mid-height (56-60% of the stature on the
/// bodies we checked); the end slabs (4% of the extent at each end) are left out of that centroid
/// so that a floor or turntable under the feet, which can outweigh the body, does not pull it down.
/// Extents are robust: the 0.1% and 99.9% quantiles of the vertices, so that a few outliers do not
/// stretch the body.
/// Units: the body's extent along its up axis, read in each unit, must be a human stature
/// (0.3-2.6 m); the four candidate ranges do not overlap, so at most one fits.
/// Neither guess knows a lying or sitting subject: later steps (segmentation) flag those.

#include "io/mesh.h"

#include <string>

namespace soma::io {

enum class LengthUnit;
enum class UpAxis;

/// \brief The file axis that points up, from the shape of a standing body.
/// \param mesh   the file's coordinates as read (any unit, not yet rotated)
/// \param reason receives how the guess was made, with its margins, when not null
/// \param confident receives false, when not null, if the margins are thin: the best spread less
///        than 1.15 times the next, or neither the footprints (within 1.5x) nor the centroid
///        (within 1% of mid-height) deciding, or the two disagreeing; the caller should warn
/// \return a signed axis (never UpAxis::Auto)
/// \throw MeshIoError for a mesh without vertices, a surface of zero area, or zero extent along
///        the chosen axis
UpAxis guessUpAxis(const Mesh& mesh, std::string* reason = nullptr, bool* confident = nullptr);

/// \brief The length unit that makes `extent` (the body's height in the file's numbers) a human
/// stature of 0.3-2.6 m.
/// \param extent height along the up axis, in the file's units (extentAlong)
/// \param path   names the file in the error
/// \param reason receives the guess and the stature it gives, when not null
/// \return mm, cm, dm or m (never LengthUnit::Auto)
/// \throw MeshIoError when no unit fits, saying what each would give
LengthUnit guessLengthUnit(double extent, const std::string& path, std::string* reason = nullptr);

/// \brief The robust extent of `mesh` along file axis `up`: from the 0.1% to the 99.9% quantile
/// of the vertices' coordinates, so a few outliers do not count.
/// \param mesh the file's coordinates as read
/// \param up   the axis; the signed axes count as their axis (Auto counts as z)
/// \return the extent in the file's units
/// \throw MeshIoError for a mesh without vertices
double extentAlong(const Mesh& mesh, UpAxis up);

} // namespace soma::io
