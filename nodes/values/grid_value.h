#pragma once
/// \file grid_value.h
/// \brief The Grid port value: one OpenVDB grid with its name and metadata; on disk, `.vdb`.

#include "graph/node.h"

#include <openvdb/openvdb.h>

namespace soma::nodes {

class GridValue : public graph::NamedValue<GridValue> {
public:
    static constexpr const char* kTypeName = "Grid";
    explicit GridValue(openvdb::GridBase::ConstPtr grid);
    const openvdb::GridBase::ConstPtr& grid() const { return grid_; }
    /// The grid as a FloatGrid; throws NodeError naming the actual type otherwise.
    openvdb::FloatGrid::ConstPtr floatGrid() const;

    graph::Hash128 contentHash() const override;
    std::size_t byteSize() const override;
    std::string summary() const override;

private:
    openvdb::GridBase::ConstPtr grid_;
};

graph::ValueType gridValueType();

/// Records on a grid which node made it, so provenance shows in any VDB viewer.
void stampProvenance(openvdb::GridBase& grid, const graph::ComputeContext& context);

} // namespace soma::nodes
