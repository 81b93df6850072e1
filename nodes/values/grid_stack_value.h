#pragma once
/// \file grid_stack_value.h
/// \brief The GridStack port value: a scale-indexed family of float grids (the MAPT per radius)
/// plus the derived JMAPT and SMAPT. On disk, one .vdb holding every grid: scale grids named by
/// radius (`mapt_r0.040`) with metadata soma_stack_role = "scale" and soma_radius (m), then
/// `jmapt` (role "jmapt") and `smapt` (role "smapt"), so Blender and vdb_print list them all.

#include "graph/node.h"

#include <openvdb/openvdb.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace soma::nodes {

class GridStackValue : public graph::NamedValue<GridStackValue> {
public:
    static constexpr const char* kTypeName = "GridStack";
    struct Scale {
        double radius = 0.0; ///< metres
        openvdb::FloatGrid::ConstPtr grid;
    };
    /// Scales are sorted by radius; `jmapt` and `smapt` may be null (a stack of scales only), and
    /// `scales` may be empty (only the joint grids were kept). Throws std::invalid_argument when
    /// both are absent or two scales share a radius.
    GridStackValue(std::vector<Scale> scales, openvdb::FloatGrid::ConstPtr jmapt, openvdb::FloatGrid::ConstPtr smapt);

    const std::vector<Scale>& scales() const { return scales_; }
    std::vector<double> radii() const;
    const openvdb::FloatGrid::ConstPtr& jmapt() const { return jmapt_; }
    const openvdb::FloatGrid::ConstPtr& smapt() const { return smapt_; }
    /// Every grid in disk order: scales by radius, then jmapt, smapt.
    openvdb::GridCPtrVec grids() const;
    /// The MAPT profile across scales at a world point (nearest voxel), for scale estimates.
    std::vector<double> profileAt(const openvdb::Vec3d& world) const;

    graph::Hash128 contentHash() const override;
    std::size_t byteSize() const override;
    std::string summary() const override;

private:
    std::vector<Scale> scales_;
    openvdb::FloatGrid::ConstPtr jmapt_, smapt_;
};

graph::ValueType gridStackValueType();

/// Writes the disk form (one .vdb) with `fileMeta` as file-level string metadata; the grids'
/// metadata are written as they are, plus soma_stack_role and soma_radius.
void writeGridStack(const std::filesystem::path& path, const GridStackValue& stack,
                    const std::map<std::string, std::string>& fileMeta = {});
/// Reads a stack back; grids are told apart by soma_stack_role, or else by name (mapt_r*/apt_r*,
/// jmapt, smapt). Throws graph::ValueLoadError on a damaged file or one that is not a stack.
std::shared_ptr<GridStackValue> readGridStack(const std::filesystem::path& path);

} // namespace soma::nodes
