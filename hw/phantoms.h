#pragma once
/// \file phantoms.h
/// \brief Analytic phantoms: closed triangle meshes whose vertices lie exactly on a known
/// surface, so every later node can be checked against closed-form volumes, areas and radii.

#include "io/mesh.h"

namespace soma::hw {

/// Icosphere: `subdivisions` halvings of an icosahedron's edges (20 * 4^n triangles).
io::Mesh sphere(double radius, int subdivisions);
/// Axis-aligned ellipsoid with semi-axes a, b, c (an icosphere scaled).
io::Mesh ellipsoid(double a, double b, double c, int subdivisions);
/// Closed cylinder along z, centred at the origin, with `segments` around and flat caps.
io::Mesh cylinder(double radius, double height, int segments);
/// Capsule along z: a cylinder of `length` between two hemispheres of `radius`.
io::Mesh capsule(double radius, double length, int segments);
/// Torus around z: tube of `minorRadius` around a circle of `majorRadius`.
io::Mesh torus(double majorRadius, double minorRadius, int segments);

/// Closed-form volumes and areas of the same shapes, for tests.
double sphereVolume(double radius);
double torusVolume(double majorRadius, double minorRadius);
double cylinderVolume(double radius, double height);
double capsuleVolume(double radius, double length);

} // namespace soma::hw
