#pragma once
/// \file principal_axis.h
/// \brief The principal axis of a point set: the direction it spreads most along (the
/// eigenvector of the largest eigenvalue of its scatter matrix about the mean), as the trunk's
/// axis through the centres of its sections or a limb's through its skin.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <vector>

namespace soma::geometry {

/// \brief The unit direction of largest spread of `points` about their mean (sign arbitrary).
/// \param points the points, at least two, in any unit
/// \param mean   where not null, receives the points' mean
/// \return the unit eigenvector of the scatter matrix's largest eigenvalue
inline Eigen::Vector3d principalAxis(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d* mean = nullptr) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : points) centre += p;
    centre /= double(points.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& p : points) cov += (p - centre) * (p - centre).transpose();
    if (mean) *mean = centre;
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
}

} // namespace soma::geometry
