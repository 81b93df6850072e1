#pragma once
/// \file point_index.h
/// \brief k-nearest-neighbour queries on mesh vertices (a nanoflann kd-tree over float
/// positions in metres). Read-only after construction, so queries may run on many threads.

#include "io/mesh.h"

#include <nanoflann.hpp>

#include <cstdint>
#include <memory>
#include <vector>

namespace soma::geometry {

class PointIndex {
public:
    /// \brief Builds the kd-tree over `points` (leaves of up to 16 points).
    /// \param points positions in metres, kept by reference: they must outlive the index and not
    ///        change while it is used
    explicit PointIndex(const std::vector<io::Vec3f>& points)
        : cloud_{&points}, tree_(std::make_unique<Tree>(3, cloud_, nanoflann::KDTreeSingleIndexAdaptorParams(16))) {
        tree_->buildIndex();
    }
    /// \brief The number of points indexed.
    std::size_t size() const { return cloud_.points->size(); }

    /// \brief Up to k nearest points to `query`, nearest first.
    /// \param query            a position in metres
    /// \param k                how many neighbours to find; 0 finds none
    /// \param indices          receives the indices into the points, room for k
    /// \param squaredDistances receives the squared distances (m^2), room for k
    /// \return how many were found: min(k, size())
    std::size_t nearest(const io::Vec3f& query, std::size_t k, std::uint32_t* indices, float* squaredDistances) const {
        if (size() == 0 || k == 0) return 0;
        return tree_->knnSearch(query.data(), k, indices, squaredDistances);
    }

private:
    struct Cloud {
        const std::vector<io::Vec3f>* points;
        std::size_t kdtree_get_point_count() const { return points->size(); }
        float kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][dim]; }
        template <class Box>
        bool kdtree_get_bbox(Box&) const {
            return false;
        }
    };
    using Tree =
        nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>, Cloud, 3, std::uint32_t>;
    Cloud cloud_;
    std::unique_ptr<Tree> tree_;
};

} // namespace soma::geometry
