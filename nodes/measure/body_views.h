#pragma once
/// \file body_views.h
/// \brief Pictures of a labelled body for QC pages: orthographic views drawn with a z-buffer
/// (flat-shaded triangles coloured by body part, surface a remesh invented to fill holes in its
/// own colour), encoded as PNG.
///
/// Why by hand: a QC page is one self-contained file made on a headless 2-core machine. OpenVDB,
/// CGAL and OpenMesh draw nothing, and an offscreen GL context (OSMesa, EGL) is a heavy
/// dependency for what a z-buffer does in milliseconds: a few hundred thousand triangles into a
/// picture 600 pixels high. libpng encodes it.

#include "io/mesh.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace soma::measure {

/// The viewer's frame: `right` and `up` span the picture, `toward` points at the viewer. Unit,
/// orthogonal, right-handed (right x up = toward).
struct ViewAxes {
    Eigen::Vector3d right, up, toward;
    /// \brief Looking at a body from `toward` (horizontal), z up: the front view's toward is the
    /// anterior.
    /// \param toward from the body to the viewer; its z is dropped, so it must not be vertical
    static ViewAxes looking(const Eigen::Vector3d& toward);
};

struct BodyView {
    int width = 0, height = 0;     ///< pixels
    double scale = 0;              ///< pixels per metre
    double left = 0, top = 0;      ///< world coordinates along right and up at the picture's left and top edges (m)
    std::vector<std::uint8_t> rgb; ///< row-major, 3 bytes per pixel, top row first
    std::size_t bodyPixels = 0;    ///< pixels showing the surface
    std::size_t fillPixels = 0;    ///< of which the fill (measured = 0)

    /// \brief Pixel coordinates (x right, y down) of a world point.
    /// \param p    world point, metres
    /// \param axes the view the picture was drawn with
    Eigen::Vector2d toPixel(const Eigen::Vector3d& p, const ViewAxes& axes) const;
};

/// \brief RGB of a body-part label (segment.body's numbers; others grey) and of the fill.
/// \param label a Part number, 1-6; anything else (unlabelled included) is grey
std::array<std::uint8_t, 3> partColour(std::int32_t label);
inline constexpr std::array<std::uint8_t, 3> kFillColour = {236, 64, 160};
inline constexpr std::array<std::uint8_t, 3> kBackground = {255, 255, 255};

/// @brief Draws `mesh` seen along -axes.toward.
/// @param mesh    triangles, metres; per-vertex `labels` colour the parts (absent: grey), the
///                `measured` scalar marks fill (0) where present
/// @param axes    the view
/// @param height  picture height in pixels (the width follows the body's extent)
/// @param margin  around the body, metres
/// @throw std::invalid_argument for a mesh without triangles or a height under 16 pixels
BodyView renderBodyView(const io::Mesh& mesh, const ViewAxes& axes, int height, double margin = 0.03);

/// \brief PNG file bytes of the view (8-bit RGB).
/// \param view a rendered view (renderBodyView)
/// @throw std::runtime_error when libpng fails
std::string encodePng(const BodyView& view);

/// \brief RFC 4648 base64, for data: URLs (no packaged C++ library of ours has one).
/// \param bytes any bytes
/// \return the text, padded with '='
std::string base64(std::string_view bytes);

} // namespace soma::measure
