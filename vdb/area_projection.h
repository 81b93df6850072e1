#pragma once
/// \file area_projection.h
/// \brief Area Projection Transform (APT) and its multiscale forms (MAPT, JMAPT, SMAPT) of an
/// oriented surface, as sparse grids: equations (1)-(4) of Giachetti and Lovato, CGF 31(5) 2012,
/// and of the thesis in shared/reference.
///
/// APT(x, S, R, sigma) is the area of the part of S whose parallel surface at distance R falls
/// inside the ball of radius sigma around x (eq. 1). MAPT(x, R) = APT(x, S, R, cR) / (4 pi R^2)
/// (eq. 3): 1 at the centre of a sphere of radius R, about c on the axis of a cylinder of radius
/// R. JMAPT = max over R of MAPT, SMAPT = the radius of that maximum (eq. 4).
///
/// How it is computed (see docs/apt.md for the measured costs):
///  1. sampling: the surface is cut into small pieces, each a sample carrying its area, position
///     and unit normal (triangles: k x k congruent sub-triangles; point clouds: one sample per
///     point, constant density);
///  2. projection ("splat"): each sample moves by R along its inward (-n), outward (+n) or both
///     normals and its area is added to the voxel that contains the moved point, in one sparse
///     grid per thread, merged with tools::SumMergeOp (docs/platform.md: concurrent writes into
///     one tree are unsafe);
///  3. kernel sum: the area in each voxel is taken as spread uniformly over that voxel, and
///     summed over the ball of radius sigma = cR (sphere kernel: the definition; by a scatter of
///     the stencil or, for wide balls, by FFT: same values), or weighted by a Gaussian (the
///     generalised kernel). See areaKernelSum() for the algorithms and their costs.
///
/// Grids follow OpenVDB conventions: a linear transform with voxel centres at i * voxelSize
/// (metres), background 0, active voxels only where projected area lands plus the kernel support.
///
/// Interruption: wasInterrupted(percent) with percent >= 0 is called from the calling thread only
/// (so an interrupter can report progress there); worker threads call wasInterrupted() with no
/// argument. An interrupted call throws vdb::Interrupted and returns nothing partial.

#include "io/mesh.h"

#include <openvdb/openvdb.h>
#include <openvdb/util/NullInterrupter.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace soma::vdb {

/// Thrown when an interrupter asks a long operation to stop.
class Interrupted : public std::runtime_error {
public:
    Interrupted() : std::runtime_error("interrupted") {}
};

/// Which parallel surface a sample projects onto.
enum class ProjectionSide {
    Inward,  ///< p - R n: centres of a consistently outward-oriented surface
    Outward, ///< p + R n
    Both     ///< both, summed: for scans, patches and meshes whose orientation cannot be trusted
};

/// The kernel that turns projected area into a transform value.
enum class ProjectionKernel {
    Sphere,  ///< indicator of the ball of radius sigma = cR (eq. 1, the definition)
    Gaussian ///< exp(-d^2 / (2 g^2)), peak 1, g = sqrt(2/pi) sigma, so the cylinder value is c too
};

/// How a kernel's sum is computed; both routes give the same values (to 1e-12 of the largest for
/// a DoubleGrid, 1e-6 for a FloatGrid, whose transforms run in single precision).
enum class KernelSumMethod {
    Automatic, ///< whichever the cost model says is cheaper for the splat and the kernel width
    Direct,    ///< sphere: a scatter of the stencil, O(N_splat r^2); Gaussian: three sparse 1D passes, O(N_out r)
    Fourier    ///< a convolution by FFT over the box around the splat: O(N_box log N_box)
};

/// Oriented area samples of a surface.
struct SurfaceSamples {
    std::vector<openvdb::Vec3s> positions; ///< metres
    std::vector<openvdb::Vec3s> normals;   ///< unit, pointing out of the shape
    std::vector<float> areas;              ///< m^2 each

    /// \brief The number of samples.
    std::size_t size() const { return positions.size(); }
    /// \brief The sum of the sample areas, m^2 (0 when empty).
    double totalArea() const;
};

/// \brief Area samples of a triangle mesh: each triangle is cut into k x k congruent
/// sub-triangles, k = ceil(longest edge / spacing), one sample at each sub-triangle's centroid
/// carrying its area; a sliver (k^2 over 4 times its area / spacing^2) gets ceil(area / spacing^2)
/// quasi-random samples (the R2 sequence) of equal area instead. Normals are the face normals
/// (counter-clockwise winding seen from outside), or, when `vertexNormals` is given (one per
/// point), the barycentric interpolation of those (the face normal where it vanishes).
/// Degenerate triangles are skipped. Throws std::invalid_argument on bad indices or spacing.
/// \param points        vertex positions, metres
/// \param triangles     vertex indices, counter-clockwise seen from outside
/// \param spacing       the longest sub-triangle edge, metres, > 0
/// \param vertexNormals one normal per point, need not be unit; null: face normals
/// \throw std::invalid_argument for a spacing not positive, a vertex normal count other than the
///        point count, or a triangle index out of range
SurfaceSamples sampleTriangleMesh(const std::vector<openvdb::Vec3s>& points,
                                  const std::vector<openvdb::Vec3I>& triangles, double spacing,
                                  const std::vector<openvdb::Vec3s>* vertexNormals = nullptr);

/// \brief sampleTriangleMesh on a Somagraph mesh (metres), with its face normals.
/// \param mesh    the mesh, metres; its normals are not used
/// \param spacing the longest sub-triangle edge, metres, > 0
/// \throw std::invalid_argument as sampleTriangleMesh
SurfaceSamples sampleTriangleMesh(const io::Mesh& mesh, double spacing);

/// \brief Area samples of a point cloud with normals, assuming a constant density: every point
/// carries `areaPerPoint` m^2 (see estimateAreaPerPoint). Normals are normalised; points with a
/// zero normal are skipped.
/// \param points       positions, metres
/// \param normals      one per point, pointing out, any length; zero or non-finite: the point is
///                     skipped
/// \param areaPerPoint m^2 per point, > 0
/// \throw std::invalid_argument for a normal count other than the point count, or an area not
///        positive
SurfaceSamples samplePointCloud(const std::vector<openvdb::Vec3s>& points, const std::vector<openvdb::Vec3s>& normals,
                                double areaPerPoint);

/// \brief Area per point of a surface sampled at a roughly constant density, from the k-th
/// nearest neighbour distance r_k of up to 2000 points: density = (k - 1) / (pi r_k^2) (the
/// unbiased estimate for a planar Poisson process), median over the points, area = 1 / density.
/// The up to 2000 points are taken at a regular stride; the search is brute force.
/// \param points the cloud, metres
/// \param k      the neighbour rank, at least 2
/// \return m^2 per point
/// \throw std::invalid_argument for k below 2, or k or fewer points
double estimateAreaPerPoint(const std::vector<openvdb::Vec3s>& points, int k = 12);

/// \brief The thesis's reference length s = sqrt(A / (80 pi)) of a surface of area A (m^2); the
/// thesis uses it as voxel size, smallest radius and radius step.
/// \param area the surface's area, m^2, > 0
/// \return s, metres
/// \throw std::invalid_argument for an area not positive
double referenceLength(double area);
/// \brief `count` radii s, 2s, ..., count * s.
/// \param referenceLength s, metres
/// \param count           the number of radii; zero or negative: none
std::vector<double> thesisRadii(double referenceLength, int count);

struct AreaProjectionSettings {
    double voxelSize = 0.0;   ///< metres; must be > 0
    double kernelScale = 0.5; ///< c in sigma = c R, in (0, 1)
    ProjectionKernel kernel = ProjectionKernel::Sphere;
    ProjectionSide side = ProjectionSide::Inward;
    bool normalize = true; ///< divide by 4 pi R^2 (MAPT, eq. 3); false leaves the APT in m^2 (eq. 1)
    /// Gaussian kernel only: voxels whose MAPT value (area / 4 pi R^2, also when normalize is
    /// false) is below this stay inactive, so the output is not the whole truncated (4 g) box.
    /// 0 keeps every positive voxel. docs/apt.md gives the sparsity and error per tolerance; the
    /// sphere kernel's support is exact already and ignores it.
    double gaussianTolerance = 0.0;
    KernelSumMethod sumMethod = KernelSumMethod::Automatic; ///< both kernels
};

/// \brief The name of a per-scale grid, e.g. scaleGridName("mapt", 0.04) == "mapt_r0.040".
/// \param prefix   "mapt", "apt", ...
/// \param radius   metres
/// \param decimals digits after the point (3: millimetres)
std::string scaleGridName(const std::string& prefix, double radius, int decimals = 3);

/// \brief Step 2 alone (the "floor" of the cost): projects every sample by `radius` and adds
/// its area (m^2) into the voxel that contains the projected point. Double precision, so that
/// sums of many small areas stay exact enough.
/// \param samples     the area samples (metres, unit normals, m^2)
/// \param radius      projection distance along the normals, metres, > 0
/// \param voxelSize   metres, > 0 and finite; voxel centres at i * voxelSize
/// \param side        inward, outward or both normals
/// \param interrupter polled (no argument) by the worker threads; null: never interrupted
/// \return the splat, named "projected_area", background 0; empty when there are no samples
/// \throw std::invalid_argument for a voxel size or radius not positive
/// \throw vdb::Interrupted when the interrupter asks
openvdb::DoubleGrid::Ptr projectArea(const SurfaceSamples& samples, double radius, double voxelSize,
                                     ProjectionSide side, openvdb::util::NullInterrupter* interrupter = nullptr);

/// \brief Step 3 alone: sums splatted area over the kernel of width sigma (metres), multiplied
/// by `scale` (1 / (4 pi R^2) for the MAPT).
///
/// Sphere kernel: every voxel's area is spread uniformly over its cell, so the weight of a
/// voxel at offset o is the volume of cell(o) inside the ball divided by the cell volume
/// (precomputed once per sigma, exact along x, 16 x 16 sub-samples across). This keeps the
/// kernel's volume and every chord length right, so the cylinder value does not jump with
/// sigma / voxel as a count of voxel centres would. The sum runs once per output column of
/// leaves (8 x 8 lines along x, one task each, no write conflicts): each non-zero splat voxel
/// within reach scatters into the column row by row, the fully covered middle of every row as
/// two entries of a fixed-point difference array spanning the column (exact cancellation, so
/// the support stays exact and the result does not depend on the thread count) and only the
/// partly covered ends voxel by voxel. With r = sigma / voxel, the cost is O(N_splat r^2)
/// (about 8 pi r^2 updates per splat voxel) rather than O(N_splat r^3) for a plain stencil, or
/// O(N_output r^3) for a gather over the dilated support (N_output >> N_splat: the support is
/// the projected surface thickened by 2r).
///
/// For wide kernels the same sum is cheaper as a convolution by FFT (FFTW) over the box that holds
/// the splat and the kernel's reach, O(N_box log N_box) whatever r: `method` Automatic picks the
/// cheaper by a cost model measured on the body study (docs/apt.md). It transforms in the
/// precision of GridT. Its values equal the direct sum's to rounding (double: about 1e-15 of the
/// largest value; single: about 2e-7); voxels below 1e-12 (double) or 1e-6 (single) of the
/// largest stay inactive, the level under which rounding could not be told from a kernel's
/// outermost sliver.
///
/// Gaussian kernel: separable, truncated at 4 g. Direct: three 1D passes (x, y, z) over sparse
/// grids, each output leaf gathering from the row of input leaves along the axis, O(N_output r);
/// Fourier: the FFT convolution above with the product of the three 1D spectra. Automatic picks
/// by the same kind of cost model. The passes keep every positive voxel of the truncated support;
/// the FFT leaves those below 1e-12 (single precision: 1e-6) of the largest value inactive.
/// Output voxels below `pruneBelow` (in output units, i.e. after `scale`) stay inactive on both
/// routes.
/// \param splat       projected area (projectArea), m^2 per voxel
/// \param kernel      sphere (ball of radius sigma) or Gaussian
/// \param sigma       the kernel radius, metres, > 0
/// \param scale       multiplies every sum (1: the APT in m^2)
/// \param interrupter polled by the sums; null: never interrupted
/// \param pruneBelow  Gaussian kernel only (the sphere ignores it): the output value under which a
///                    voxel stays inactive, >= 0; 0 keeps every positive voxel
/// \param method      Direct, Fourier, or Automatic (the cost model, direct when the FFT box is too
///                    large)
/// \return the sums, with the splat's transform, unnamed
/// \throw std::invalid_argument for sigma not positive, pruneBelow negative, or Fourier asked for
///        on a box of more than 2^27 voxels
/// \throw std::runtime_error when FFTW cannot plan a transform; std::bad_alloc when its buffers
///        cannot be allocated
/// \throw vdb::Interrupted when the interrupter asks
template <typename GridT = openvdb::FloatGrid>
typename GridT::Ptr areaKernelSum(const openvdb::DoubleGrid& splat, ProjectionKernel kernel, double sigma, double scale,
                                  openvdb::util::NullInterrupter* interrupter = nullptr, double pruneBelow = 0.0,
                                  KernelSumMethod method = KernelSumMethod::Automatic);

/// \brief The APT (settings.normalize false, m^2) or the MAPT at one radius (metres). The grid is
/// named scaleGridName("mapt" or "apt", radius) and carries metadata soma_radius (m),
/// soma_kernel, soma_kernel_scale, soma_side (and soma_quantity).
/// \param samples     the area samples
/// \param radius      R, metres, > 0
/// \param settings    voxel size, c, kernel, side, normalisation, Gaussian tolerance, sum method
/// \param interrupter called with percent (0, 30, 100) from the calling thread and without by
///                    the workers; null: never interrupted
/// \throw std::invalid_argument for a Gaussian tolerance below 0, a voxel size or radius not
///        positive, c outside (0, 1), or as areaKernelSum
/// \throw vdb::Interrupted when the interrupter asks
template <typename GridT = openvdb::FloatGrid>
typename GridT::Ptr areaProjection(const SurfaceSamples& samples, double radius, const AreaProjectionSettings& settings,
                                   openvdb::util::NullInterrupter* interrupter = nullptr);

template <typename GridT>
struct MultiscaleAreaProjection {
    std::vector<double> radii;               ///< ascending, metres
    std::vector<typename GridT::Ptr> scales; ///< MAPT per radius (empty unless kept)
    typename GridT::Ptr jmapt;               ///< max over the radii ("jmapt")
    typename GridT::Ptr smapt;               ///< radius (m) of that max ("smapt")
};

/// \brief MAPT at every radius (sorted, duplicates removed), with the JMAPT and SMAPT (eq. 4).
/// With keepScales false only the JMAPT and SMAPT are kept, so memory stays that of three grids.
/// Scale grids are named so that names stay unique (mapt_r0.040, or more decimals when needed;
/// apt_r... when settings.normalize is false).
/// \param samples     the area samples
/// \param radii       metres; sorted and deduplicated here, all > 0
/// \param settings    as for areaProjection
/// \param keepScales  keep every per-radius grid in `scales`; false: only JMAPT and SMAPT
/// \param interrupter called with percent per radius from the calling thread; null: never
///                    interrupted
/// \throw std::invalid_argument for no radius, a radius not positive, or as areaProjection
/// \throw vdb::Interrupted when the interrupter asks
template <typename GridT = openvdb::FloatGrid>
MultiscaleAreaProjection<GridT> multiscaleAreaProjection(const SurfaceSamples& samples, std::vector<double> radii,
                                                         const AreaProjectionSettings& settings, bool keepScales = true,
                                                         openvdb::util::NullInterrupter* interrupter = nullptr);

/// \brief The radius of the symmetry at a point, recovered from its MAPT profile across scales.
///
/// The literal transform peaks below the true radius R (sphere: 2.25 at R / (1 + c); cylinder:
/// about 0.55 at 0.85 R, for c = 0.5), so SMAPT is a biased scale. Both shapes are non-zero
/// exactly for R' in [R / (1 + c), R / (1 - c)], i.e. for u = R / R' in [1 - c, 1 + c], symmetric
/// about u = 1. The estimate is the weighted harmonic mean 1 / R0 = sum(w_i / R_i) / sum(w_i),
/// w_i = MAPT_i dR_i / sqrt(R_i) (dR_i the radius spacing around R_i, negative MAPT counted as
/// 0), which averages u over the density
/// A(u) sqrt(u) (A: projected area). It is then corrected by the closed forms for c: the ratio
/// t = R'_peak / R0 tells a sphere from a cylinder and selects, by linear interpolation, the
/// known bias of the mean (docs/apt.md has the derivation). Amplitude-free, so holes that remove
/// area evenly do not bias it. Returns 0 when the profile is all zero.
struct SymmetryScale {
    double radius = 0.0;     ///< the estimate of the true radius (m)
    double meanRadius = 0.0; ///< R0, before the shape correction
    double peakRadius = 0.0; ///< argmax of the profile, refined by a parabola (m)
    double peakValue = 0.0;  ///< the profile's maximum (the JMAPT there)
    double sphericity = 0.0; ///< 1 for the sphere closed form, 0 for the cylinder one (clamped)
};
/// \brief The symmetry radius of one point from its MAPT profile (see SymmetryScale).
/// \param radii       ascending, metres
/// \param profile     the MAPT at each radius (one value per radius)
/// \param kernelScale c of the transform, in (0, 1)
/// \return the estimate; all zero for an empty or all-zero profile
/// \throw std::invalid_argument when the profile and radii differ in length
SymmetryScale estimateSymmetryScale(const std::vector<double>& radii, const std::vector<double>& profile,
                                    double kernelScale = 0.5);

/// The closed forms of the literal transform across scales, for a sphere and an infinite
/// cylinder of radius R: value at the centre / axis, and its peak (value, R'/R) over R'.
///
/// \brief The MAPT at a sphere's centre: (R / R')^2 where |R - R'| <= c R', else 0.
/// \param trueRadius  R, the sphere's radius, metres
/// \param radius      R', the transform's radius, metres, > 0
/// \param kernelScale c
double sphereCentreMapt(double trueRadius, double radius, double kernelScale);
/// \brief The MAPT on an infinite cylinder's axis: R sqrt(c^2 R'^2 - (R - R')^2) / R'^2, 0 where the
/// root is not positive.
/// \param trueRadius  R, the cylinder's radius, metres
/// \param radius      R', the transform's radius, metres, > 0
/// \param kernelScale c
double cylinderAxisMapt(double trueRadius, double radius, double kernelScale);
/// \brief The sphere's JMAPT peak value.
/// \param kernelScale c
double sphereJmaptPeak(double kernelScale); ///< (1 + c)^2
/// \brief R'/R at the sphere's peak.
/// \param kernelScale c
double sphereJmaptPeakRatio(double kernelScale); ///< 1 / (1 + c)
/// \brief The cylinder's JMAPT peak value.
/// \param kernelScale c
double cylinderJmaptPeak(double kernelScale); ///< u sqrt(c^2 - (u - 1)^2), u = (3 + sqrt(1 + 8c^2)) / 4
/// \brief R'/R at the cylinder's peak.
/// \param kernelScale c
double cylinderJmaptPeakRatio(double kernelScale); ///< 1 / u

extern template openvdb::FloatGrid::Ptr areaKernelSum<openvdb::FloatGrid>(const openvdb::DoubleGrid&, ProjectionKernel,
                                                                          double, double,
                                                                          openvdb::util::NullInterrupter*, double,
                                                                          KernelSumMethod);
extern template openvdb::DoubleGrid::Ptr areaKernelSum<openvdb::DoubleGrid>(const openvdb::DoubleGrid&,
                                                                            ProjectionKernel, double, double,
                                                                            openvdb::util::NullInterrupter*, double,
                                                                            KernelSumMethod);
extern template openvdb::FloatGrid::Ptr areaProjection<openvdb::FloatGrid>(const SurfaceSamples&, double,
                                                                           const AreaProjectionSettings&,
                                                                           openvdb::util::NullInterrupter*);
extern template openvdb::DoubleGrid::Ptr areaProjection<openvdb::DoubleGrid>(const SurfaceSamples&, double,
                                                                             const AreaProjectionSettings&,
                                                                             openvdb::util::NullInterrupter*);
extern template MultiscaleAreaProjection<openvdb::FloatGrid>
multiscaleAreaProjection<openvdb::FloatGrid>(const SurfaceSamples&, std::vector<double>, const AreaProjectionSettings&,
                                             bool, openvdb::util::NullInterrupter*);
extern template MultiscaleAreaProjection<openvdb::DoubleGrid>
multiscaleAreaProjection<openvdb::DoubleGrid>(const SurfaceSamples&, std::vector<double>, const AreaProjectionSettings&,
                                              bool, openvdb::util::NullInterrupter*);

} // namespace soma::vdb
