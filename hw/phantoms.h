#pragma once
/// \file phantoms.h
/// \brief Analytic phantoms: closed triangle meshes whose vertices lie exactly on a known
/// surface, so every later node can be checked against closed-form volumes, areas and radii.

#include "io/mesh.h"

namespace soma::hw {

/// \brief Icosphere: `subdivisions` halvings of an icosahedron's edges (20 * 4^n triangles).
/// \param radius       metres
/// \param subdivisions 0 (the icosahedron) to 8
/// \throw std::invalid_argument for subdivisions outside [0, 8]
io::Mesh sphere(double radius, int subdivisions);
/// \brief Axis-aligned ellipsoid with semi-axes a, b, c (an icosphere scaled).
/// \param a along x, metres, positive
/// \param b along y, metres, positive
/// \param c along z, metres, positive
/// \param subdivisions as for sphere
/// \throw std::invalid_argument for a semi-axis that is not positive, or as sphere
io::Mesh ellipsoid(double a, double b, double c, int subdivisions);
/// \brief Closed cylinder along z, centred at the origin, with `segments` around and flat caps.
/// \param radius   metres, positive
/// \param height   metres, positive
/// \param segments around, at least 8
/// \throw std::invalid_argument otherwise
io::Mesh cylinder(double radius, double height, int segments);
/// \brief Capsule along z: a cylinder of `length` between two hemispheres of `radius`.
/// \param radius   metres, positive
/// \param length   of the cylindrical part, metres; 0 gives a sphere
/// \param segments around, at least 8
/// \throw std::invalid_argument otherwise
io::Mesh capsule(double radius, double length, int segments);
/// \brief Torus around z: tube of `minorRadius` around a circle of `majorRadius`.
/// \param majorRadius metres, larger than minorRadius
/// \param minorRadius metres, positive
/// \param segments    around each circle, at least 8
/// \throw std::invalid_argument otherwise
io::Mesh torus(double majorRadius, double minorRadius, int segments);

/// Closed-form volumes and areas of the same shapes, for tests.
/// \brief 4/3 pi r^3, m^3.
/// \param radius metres
double sphereVolume(double radius);
/// \brief 2 pi^2 R r^2, m^3.
/// \param majorRadius metres
/// \param minorRadius metres
double torusVolume(double majorRadius, double minorRadius);
/// \brief pi r^2 h, m^3.
/// \param radius metres
/// \param height metres
double cylinderVolume(double radius, double height);
/// \brief The cylinder's volume plus a sphere's, m^3.
/// \param radius metres
/// \param length of the cylindrical part, metres
double capsuleVolume(double radius, double length);

} // namespace soma::hw
