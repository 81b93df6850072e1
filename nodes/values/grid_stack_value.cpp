#include "nodes/values/grid_stack_value.h"

#include "vdb/grid_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <ostream>
#include <streambuf>

namespace soma::nodes {

namespace fs = std::filesystem;
using openvdb::FloatGrid;

namespace {

/// An output stream buffer that feeds a hasher, so a stack is hashed without a copy in memory.
class HashingBuf : public std::streambuf {
public:
    explicit HashingBuf(graph::Hasher& hasher) : hasher_(hasher) {}

protected:
    std::streamsize xsputn(const char* s, std::streamsize n) override {
        hasher_.bytes(s, static_cast<std::size_t>(n));
        return n;
    }
    int_type overflow(int_type ch) override {
        if (ch != traits_type::eof()) {
            char c = static_cast<char>(ch);
            hasher_.bytes(&c, 1);
        }
        return ch;
    }

private:
    graph::Hasher& hasher_;
};

/// A grid sharing `grid`'s tree with its own metadata, so writing can add roles to const grids.
FloatGrid::Ptr shallowCopy(const FloatGrid::ConstPtr& grid) {
    FloatGrid::Ptr copy = openvdb::gridPtrCast<FloatGrid>(grid->copyGridWithNewTree());
    copy->setTree(std::const_pointer_cast<openvdb::FloatTree>(grid->constTreePtr()));
    return copy;
}

std::string role(const openvdb::GridBase& grid) {
    if (auto meta = grid.getMetadata<openvdb::StringMetadata>("soma_stack_role")) return meta->value();
    const std::string& name = grid.getName();
    if (name == "jmapt" || name == "smapt") return name;
    if (name.rfind("mapt_r", 0) == 0 || name.rfind("apt_r", 0) == 0) return "scale";
    return {};
}

double radiusOf(const openvdb::GridBase& grid) {
    if (auto meta = grid.getMetadata<openvdb::DoubleMetadata>("soma_radius")) return meta->value();
    if (auto meta = grid.getMetadata<openvdb::FloatMetadata>("soma_radius")) return meta->value();
    const std::string& name = grid.getName();
    std::size_t at = name.rfind("_r");
    if (at == std::string::npos) throw graph::ValueLoadError("scale grid '" + name + "' has no radius");
    try {
        return std::stod(name.substr(at + 2));
    } catch (const std::exception&) {
        throw graph::ValueLoadError("scale grid '" + name + "' has no radius");
    }
}

} // namespace

GridStackValue::GridStackValue(std::vector<Scale> scales, FloatGrid::ConstPtr jmapt, FloatGrid::ConstPtr smapt)
    : scales_(std::move(scales)), jmapt_(std::move(jmapt)), smapt_(std::move(smapt)) {
    if (scales_.empty() && !jmapt_) throw std::invalid_argument("GridStackValue needs scale grids or a JMAPT");
    for (const Scale& s : scales_)
        if (!s.grid) throw std::invalid_argument("GridStackValue: null scale grid");
    std::sort(scales_.begin(), scales_.end(), [](const Scale& a, const Scale& b) { return a.radius < b.radius; });
    for (std::size_t i = 1; i < scales_.size(); ++i)
        if (scales_[i].radius == scales_[i - 1].radius)
            throw std::invalid_argument(fmt::format("GridStackValue: two scales of radius {}", scales_[i].radius));
}

std::vector<double> GridStackValue::radii() const {
    std::vector<double> r;
    for (const Scale& s : scales_) r.push_back(s.radius);
    return r;
}

openvdb::GridCPtrVec GridStackValue::grids() const {
    openvdb::GridCPtrVec grids;
    for (const Scale& s : scales_) grids.push_back(s.grid);
    if (jmapt_) grids.push_back(jmapt_);
    if (smapt_) grids.push_back(smapt_);
    return grids;
}

std::vector<double> GridStackValue::profileAt(const openvdb::Vec3d& world) const {
    std::vector<double> profile;
    for (const Scale& s : scales_) {
        openvdb::Coord ijk = s.grid->transform().worldToIndexCellCentered(world);
        profile.push_back(s.grid->getConstAccessor().getValue(ijk));
    }
    return profile;
}

graph::Hash128 GridStackValue::contentHash() const {
    graph::Hasher hasher;
    hasher.field(kTypeName);
    for (const Scale& s : scales_) hasher.bytes(&s.radius, sizeof s.radius);
    // Grid by grid rather than through io::Stream, whose archive header carries a fresh random
    // UUID on every write (so the same grids would hash differently each time).
    HashingBuf buf(hasher);
    std::ostream out(&buf);
    for (const auto& grid : grids()) {
        hasher.field(grid->getName()).field(grid->type());
        grid->writeMeta(out);
        grid->transform().write(out);
        grid->writeTopology(out);
        grid->writeBuffers(out);
    }
    out.flush();
    return hasher.digest();
}

std::size_t GridStackValue::byteSize() const {
    std::size_t bytes = sizeof(*this);
    for (const auto& grid : grids()) bytes += static_cast<std::size_t>(grid->memUsage());
    return bytes;
}

std::string GridStackValue::summary() const {
    std::size_t active = 0;
    for (const Scale& s : scales_) active += s.grid->activeVoxelCount();
    std::string text = fmt::format("{} scales", scales_.size());
    if (!scales_.empty())
        text += fmt::format(" ({:.3f} .. {:.3f} m, {} active voxels)", scales_.front().radius, scales_.back().radius,
                            active);
    if (jmapt_) text += fmt::format(", jmapt {} active voxels", jmapt_->activeVoxelCount());
    if (smapt_) text += ", smapt";
    return text;
}

void writeGridStack(const fs::path& path, const GridStackValue& stack,
                    const std::map<std::string, std::string>& fileMeta) {
    openvdb::GridCPtrVec grids;
    std::string radii;
    for (const GridStackValue::Scale& s : stack.scales()) {
        FloatGrid::Ptr g = shallowCopy(s.grid);
        g->insertMeta("soma_stack_role", openvdb::StringMetadata("scale"));
        g->insertMeta("soma_radius", openvdb::DoubleMetadata(s.radius));
        grids.push_back(g);
        radii += (radii.empty() ? "" : " ") + fmt::format("{}", s.radius);
    }
    for (const auto& [grid, name] : {std::pair{stack.jmapt(), "jmapt"}, std::pair{stack.smapt(), "smapt"}}) {
        if (!grid) continue;
        FloatGrid::Ptr g = shallowCopy(grid);
        g->insertMeta("soma_stack_role", openvdb::StringMetadata(name));
        grids.push_back(g);
    }
    std::map<std::string, std::string> meta = fileMeta;
    meta["soma_value_type"] = GridStackValue::kTypeName;
    meta["soma_radii"] = radii;
    vdb::writeGrids(path, grids, meta);
}

std::shared_ptr<GridStackValue> readGridStack(const fs::path& path) {
    openvdb::GridPtrVec grids;
    try {
        grids = vdb::readGrids(path);
    } catch (const std::exception& e) {
        throw graph::ValueLoadError(e.what());
    }
    std::vector<GridStackValue::Scale> scales;
    FloatGrid::ConstPtr jmapt, smapt;
    for (const openvdb::GridBase::Ptr& grid : grids) {
        std::string r = role(*grid);
        if (r.empty()) continue;
        FloatGrid::Ptr floats = openvdb::GridBase::grid<FloatGrid>(grid);
        if (!floats)
            throw graph::ValueLoadError(
                fmt::format("{}: grid '{}' is not a float grid", path.string(), grid->getName()));
        if (r == "jmapt")
            jmapt = floats;
        else if (r == "smapt")
            smapt = floats;
        else
            scales.push_back({radiusOf(*floats), floats});
    }
    try {
        return std::make_shared<GridStackValue>(std::move(scales), jmapt, smapt);
    } catch (const std::invalid_argument& e) {
        throw graph::ValueLoadError(path.string() + ": not a grid stack: " + e.what());
    }
}

graph::ValueType gridStackValueType() {
    return graph::oneFileValueType<GridStackValue>(
        "MAPT grids per radius (mapt_r0.040 ...) with jmapt and smapt; one .vdb", ".vdb",
        [](const GridStackValue& value, const fs::path& file) { writeGridStack(file, value); },
        [](const fs::path& file) { return readGridStack(file); });
}

} // namespace soma::nodes
