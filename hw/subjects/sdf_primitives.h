#pragma once
/// \file sdf_primitives.h
/// \brief Signed distance functions (m, negative inside) of the shapes the built-in body is
/// blended from. Ellipsoid and ellipse use Quilez's first-order estimate, exact on the surface
/// and close to the true distance near it, which is all a narrow band needs.

#include <openvdb/math/Mat3.h>
#include <openvdb/math/Vec3.h>

#include <algorithm>
#include <cmath>

namespace soma::hw::sdf {

using Vec3 = openvdb::Vec3d;
using Mat3 = openvdb::Mat3d;

/// \brief Polynomial smooth minimum: blends two surfaces over a band of width `k` (m); k = 0 is min.
/// \param a the first signed distance, metres
/// \param b the second signed distance, metres
/// \param k the blend width, metres; zero or negative: the plain minimum
/// \return min(a, b), lowered by up to k / 4 where |a - b| < k
inline double smoothMin(double a, double b, double k) {
    if (k <= 0) return std::min(a, b);
    double h = std::max(k - std::abs(a - b), 0.0) / k;
    return std::min(a, b) - h * h * k * 0.25;
}

/// \brief Estimated signed distance to the 2D ellipse with semi-axes a (x) and b (y), centred at
/// the origin.
/// \param x the point's x, metres
/// \param y the point's y, metres
/// \param a the semi-axis along x, metres, > 0
/// \param b the semi-axis along y, metres, > 0
/// \return the estimate, negative inside; -min(a, b) at the centre
inline double ellipse(double x, double y, double a, double b) {
    double k0 = std::hypot(x / a, y / b);
    double k1 = std::hypot(x / (a * a), y / (b * b));
    if (k1 < 1e-12) return -std::min(a, b);
    return k0 * (k0 - 1.0) / k1;
}

struct Ellipsoid {
    Vec3 centre;
    Mat3 axes = Mat3::identity(); ///< columns: the local x, y, z axes in world space
    /// m, the semi-axes along the local axes, each > 0
    Vec3 radii;
    /// \brief The estimated signed distance of p, metres, negative inside (-min radius at the centre).
    /// \param p world point, metres
    double operator()(const Vec3& p) const {
        Vec3 q = axes.transpose() * (p - centre);
        Vec3 s(q[0] / radii[0], q[1] / radii[1], q[2] / radii[2]);
        Vec3 s2(s[0] / radii[0], s[1] / radii[1], s[2] / radii[2]);
        double k0 = s.length(), k1 = s2.length();
        if (k1 < 1e-12) return -std::min({radii[0], radii[1], radii[2]});
        return k0 * (k0 - 1.0) / k1;
    }
};

/// A cone with spherical ends of radii ra at a and rb at b (exact; Quilez's sdRoundCone).
struct RoundCone {
    Vec3 a, b;
    double ra = 0, rb = 0;
    /// \brief The exact signed distance of p, metres, negative inside.
    /// \param p world point, metres; a and b must differ
    double operator()(const Vec3& p) const {
        Vec3 ba = b - a;
        double l2 = ba.dot(ba);
        double rr = ra - rb;
        double a2 = l2 - rr * rr;
        double il2 = 1.0 / l2;
        Vec3 pa = p - a;
        double y = pa.dot(ba);
        double z = y - l2;
        Vec3 w = pa * l2 - ba * y;
        double x2 = w.dot(w);
        double y2 = y * y * l2;
        double z2 = z * z * l2;
        double k = (rr > 0 ? 1 : rr < 0 ? -1 : 0) * rr * rr * x2;
        if ((z > 0 ? 1 : z < 0 ? -1 : 0) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - rb;
        if ((y > 0 ? 1 : y < 0 ? -1 : 0) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - ra;
        return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - ra;
    }
    /// \brief Radius of the cone at parameter t in [0, 1] along a -> b (spheres' envelope, to first
    /// order).
    /// \param t 0 at a, 1 at b
    double radiusAt(double t) const { return ra + (rb - ra) * t; }
};

/// Box of half extents `half` (m, the rounding included) with edges rounded by `rounding` (exact).
struct RoundBox {
    Vec3 centre;
    Mat3 axes = Mat3::identity();
    Vec3 half;
    double rounding = 0;
    /// \brief The exact signed distance of p, metres, negative inside.
    /// \param p world point, metres
    double operator()(const Vec3& p) const {
        Vec3 q = axes.transpose() * (p - centre);
        Vec3 d(std::abs(q[0]) - half[0] + rounding, std::abs(q[1]) - half[1] + rounding,
               std::abs(q[2]) - half[2] + rounding);
        Vec3 outside(std::max(d[0], 0.0), std::max(d[1], 0.0), std::max(d[2], 0.0));
        return outside.length() + std::min(std::max({d[0], d[1], d[2]}), 0.0) - rounding;
    }
};

/// \brief Rotation whose columns are an orthonormal frame with z along `axis` and x as close as
/// possible to `hintX`.
/// \param axis  the frame's z direction, any length but zero
/// \param hintX the wanted x direction; parallel to `axis` (or zero): world x, or world y when
///              `axis` is near x
/// \throw openvdb::ArithmeticError for a zero `axis`
inline Mat3 frameAlong(const Vec3& axis, const Vec3& hintX) {
    Vec3 z = axis.unit();
    Vec3 x = hintX - z * hintX.dot(z);
    if (x.length() < 1e-9) x = std::abs(z[0]) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0), x = x - z * x.dot(z);
    x.normalize();
    Vec3 y = z.cross(x);
    Mat3 m;
    m.setColumns(x, y, z);
    return m;
}

} // namespace soma::hw::sdf
