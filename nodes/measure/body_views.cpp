#include "nodes/measure/body_views.h"

#include "io/mesh_scalars.h"
#include "geometry/vec3.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace soma::measure {

ViewAxes ViewAxes::looking(const Eigen::Vector3d& toward) {
    ViewAxes a;
    a.up = Eigen::Vector3d::UnitZ();
    a.toward = Eigen::Vector3d(toward.x(), toward.y(), 0).normalized();
    a.right = a.up.cross(a.toward); // right x up = toward
    return a;
}

Eigen::Vector2d BodyView::toPixel(const Eigen::Vector3d& p, const ViewAxes& axes) const {
    return {(p.dot(axes.right) - left) * scale, (top - p.dot(axes.up)) * scale};
}

std::array<std::uint8_t, 3> partColour(std::int32_t label) {
    switch (label) {
    case 1: return {222, 170, 110}; // head
    case 2: return {90, 140, 210};  // trunk
    case 3: return {240, 150, 60};  // left arm
    case 4: return {150, 110, 200}; // right arm
    case 5: return {80, 170, 100};  // left leg
    case 6: return {200, 185, 60};  // right leg
    default: return {160, 160, 160};
    }
}

namespace {

struct Projected {
    double x, y, depth;
};

// The majority label of a triangle's vertices (the first one's on a three-way tie).
std::int32_t triangleLabel(const io::Mesh& mesh, const io::Triangle& t) {
    if (mesh.labels.size() != mesh.vertexCount()) return 0;
    const std::int32_t a = mesh.labels[t[0]], b = mesh.labels[t[1]], c = mesh.labels[t[2]];
    return (b == c && a != b) ? b : a;
}

} // namespace

BodyView renderBodyView(const io::Mesh& mesh, const ViewAxes& axes, int height, double margin) {
    if (mesh.triangles.empty()) throw std::invalid_argument("renderBodyView: the mesh has no triangles");
    if (height < 16) throw std::invalid_argument("renderBodyView: a picture under 16 pixels high");
    std::vector<Eigen::Vector3d> world(mesh.positions.size());
    double lo[2] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    double hi[2] = {-lo[0], -lo[1]};
    for (std::size_t v = 0; v < world.size(); ++v) {
        const io::Vec3f& q = mesh.positions[v];
        world[v] = geometry::toEigen(q);
        const double r = world[v].dot(axes.right), u = world[v].dot(axes.up);
        lo[0] = std::min(lo[0], r), hi[0] = std::max(hi[0], r), lo[1] = std::min(lo[1], u), hi[1] = std::max(hi[1], u);
    }
    BodyView view;
    view.height = height;
    view.scale = height / (hi[1] - lo[1] + 2 * margin);
    view.width = std::max(16, int(std::ceil((hi[0] - lo[0] + 2 * margin) * view.scale)));
    view.left = lo[0] - margin, view.top = hi[1] + margin;
    view.rgb.assign(std::size_t(view.width) * height * 3, kBackground[0]);
    std::vector<double> depth(std::size_t(view.width) * height, -std::numeric_limits<double>::infinity());
    std::vector<std::uint8_t> isFill(depth.size(), 0);
    const std::vector<float>* measured = io::vertexScalar(mesh, io::kMeasuredScalar);
    for (const io::Triangle& t : mesh.triangles) {
        Projected p[3];
        for (int k = 0; k < 3; ++k) {
            const Eigen::Vector2d px = view.toPixel(world[t[k]], axes);
            p[k] = {px.x(), px.y(), world[t[k]].dot(axes.toward)};
        }
        const double area = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
        if (std::abs(area) < 1e-12) continue;
        // Flat Lambert shading by the light at the viewer, both sides lit (scans are open).
        const Eigen::Vector3d n = (world[t[1]] - world[t[0]]).cross(world[t[2]] - world[t[0]]).normalized();
        const double shade = 0.35 + 0.65 * std::abs(n.dot(axes.toward));
        const bool fill = measured && ((*measured)[t[0]] + (*measured)[t[1]] + (*measured)[t[2]]) < 1.5f;
        const std::array<std::uint8_t, 3> base = fill ? kFillColour : partColour(triangleLabel(mesh, t));
        const int x0 = std::max(0, int(std::floor(std::min({p[0].x, p[1].x, p[2].x}))));
        const int x1 = std::min(view.width - 1, int(std::ceil(std::max({p[0].x, p[1].x, p[2].x}))));
        const int y0 = std::max(0, int(std::floor(std::min({p[0].y, p[1].y, p[2].y}))));
        const int y1 = std::min(height - 1, int(std::ceil(std::max({p[0].y, p[1].y, p[2].y}))));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                // Barycentric weights at the pixel's centre; inside when all share the area's sign.
                const double cx = x + 0.5, cy = y + 0.5;
                const double w0 = ((p[1].x - cx) * (p[2].y - cy) - (p[2].x - cx) * (p[1].y - cy)) / area;
                const double w1 = ((p[2].x - cx) * (p[0].y - cy) - (p[0].x - cx) * (p[2].y - cy)) / area;
                const double w2 = 1 - w0 - w1;
                if (w0 < 0 || w1 < 0 || w2 < 0) continue;
                const double z = w0 * p[0].depth + w1 * p[1].depth + w2 * p[2].depth;
                const std::size_t at = std::size_t(y) * view.width + x;
                if (z <= depth[at]) continue;
                depth[at] = z;
                isFill[at] = fill;
                for (int c = 0; c < 3; ++c) view.rgb[3 * at + c] = std::uint8_t(std::lround(base[c] * shade));
            }
    }
    for (std::size_t at = 0; at < depth.size(); ++at)
        if (std::isfinite(depth[at])) ++view.bodyPixels, view.fillPixels += isFill[at];
    return view;
}

std::string encodePng(const BodyView& view) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = png_uint_32(view.width);
    image.height = png_uint_32(view.height);
    image.format = PNG_FORMAT_RGB;
    png_alloc_size_t size = 0;
    if (!png_image_write_to_memory(&image, nullptr, &size, 0, view.rgb.data(), 0, nullptr))
        throw std::runtime_error(std::string("PNG encoding failed: ") + image.message);
    std::string bytes(size, '\0');
    if (!png_image_write_to_memory(&image, bytes.data(), &size, 0, view.rgb.data(), 0, nullptr))
        throw std::runtime_error(std::string("PNG encoding failed: ") + image.message);
    bytes.resize(size);
    return bytes;
}

std::string base64(std::string_view bytes) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
        std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16;
        if (n > 1) v |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
        if (n > 2) v |= std::uint8_t(bytes[i + 2]);
        for (std::size_t k = 0; k < 4; ++k) out += k <= n ? digits[(v >> (18 - 6 * k)) & 63] : '=';
    }
    return out;
}

} // namespace soma::measure
