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
    /// Indexes `points` (kept by reference: they must outlive the index).
    explicit PointIndex(const std::vector<io::Vec3f>& points)
        : cloud_{&points}, tree_(std::make_unique<Tree>(3, cloud_, nanoflann::KDTreeSingleIndexAdaptorParams(16))) {
        tree_->buildIndex();
    }
    std::size_t size() const { return cloud_.points->size(); }

    /// Up to k nearest points to `query`: indices and squared distances (m^2), nearest first.
    std::size_t nearest(const io::Vec3f& query, std::size_t k, std::uint32_t* indices, float* squaredDistances) const {
        if (size() == 0 || k == 0) return 0;
        return tree_->knnSearch(query.data(), k, indices, squaredDistances);
    }

private:
    struct Cloud {
        const std::vector<io::Vec3f>* points;
        std::size_t kdtree_get_point_count() const { return points->size(); }
        float kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][dim]; }
        template <class Box> bool kdtree_get_bbox(Box&) const { return false; }
    };
    using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>, Cloud, 3, std::uint32_t>;
    Cloud cloud_;
    std::unique_ptr<Tree> tree_;
};

} // namespace soma::geometry
