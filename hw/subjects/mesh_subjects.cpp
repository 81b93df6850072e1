// MakeHuman and SMPL bodies as subjects with ground truth.
#include "hw/subjects/mesh_subjects.h"

#include "io/mesh_io.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace soma::hw {

namespace fs = std::filesystem;

namespace {

/// Feet on z = 0, the vertical axis through the middle of the bounding box.
void standOnFloor(io::Mesh& m) {
    float lo[3] = {1e9f, 1e9f, 1e9f}, hi[3] = {-1e9f, -1e9f, -1e9f};
    for (const io::Vec3f& p : m.positions)
        for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], p[i]), hi[i] = std::max(hi[i], p[i]);
    for (io::Vec3f& p : m.positions) p = {p[0] - 0.5f * (lo[0] + hi[0]), p[1] - 0.5f * (lo[1] + hi[1]), p[2] - lo[2]};
}

// Height bands from standard proportions; arms are what reaches beyond the trunk's breadth.
void labelByGeometry(io::Mesh& m, double stature) {
    m.labels.assign(m.vertexCount(), static_cast<std::int32_t>(BodyPart::Trunk));
    double trunkHalf = 0.105 * stature; // about half the biacromial breadth less the deltoids
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        const io::Vec3f& p = m.positions[i];
        double z = p[2] / stature, x = p[0];
        BodyPart part = BodyPart::Trunk;
        if (std::abs(x) > trunkHalf && z > 0.45) part = x > 0 ? BodyPart::ArmLeft : BodyPart::ArmRight;
        else if (z > 0.845) part = BodyPart::Head;
        else if (z < 0.47) part = x > 0 ? BodyPart::LegLeft : BodyPart::LegRight;
        m.labels[i] = static_cast<std::int32_t>(part);
    }
}

Subject finish(io::Mesh mesh, std::string name) {
    standOnFloor(mesh);
    Subject s;
    s.name = std::move(name);
    std::size_t top = 0;
    for (std::size_t i = 0; i < mesh.vertexCount(); ++i)
        if (mesh.positions[i][2] > mesh.positions[top][2]) top = i;
    s.stature = mesh.positions[top][2];
    labelByGeometry(mesh, s.stature);
    s.landmarks.push_back({"vertex", openvdb::Vec3d(mesh.positions[top][0], mesh.positions[top][1], mesh.positions[top][2])});
    s.measurements["stature"] = s.stature;
    s.mesh = std::move(mesh);
    return s;
}

/// Adds weight * offsets of a MakeHuman target (lines "index dx dy dz", decimetres, y up).
void applyTarget(io::Mesh& mesh, const fs::path& file, double weight) {
    if (weight <= 0) return;
    std::ifstream in(file);
    if (!in) throw std::runtime_error("cannot read MakeHuman target " + file.string());
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream fields(line);
        std::size_t index;
        double dx, dy, dz;
        if (!(fields >> index >> dx >> dy >> dz)) throw std::runtime_error(file.string() + ": malformed line '" + line + "'");
        if (index >= mesh.vertexCount()) continue; // helper geometry beyond the body group
        // Same conversion as the reader's: decimetres to metres, (x, y, z) y-up to (x, -z, y) z-up.
        io::Vec3f& p = mesh.positions[index];
        p[0] += float(0.1 * weight * dx), p[1] += float(-0.1 * weight * dz), p[2] += float(0.1 * weight * dy);
    }
}

/// MakeHuman's macro modifier weights for one of min/average/max: a tent on [0, 1].
double levelWeight(double value, int level) {
    if (level == 0) return std::max(0.0, 1 - 2 * value);
    if (level == 2) return std::max(0.0, 2 * value - 1);
    return 1 - std::abs(2 * value - 1);
}

} // namespace

Subject makeHumanSubject(const std::string& dataDir, const MakeHumanBuild& build) {
    fs::path root = fs::path(dataDir) / "makehuman";
    io::ReadOptions options;
    options.units = io::LengthUnit::Decimetre, options.up = io::UpAxis::Y, options.objGroups = {"body"};
    // The body group is the first 13,380 vertices of base.obj, kept in order by the reader, so
    // target indices below that count address the same vertices.
    io::Mesh mesh = io::readMesh((root / "base.obj").string(), options);
    // Sex comes from the ethnic targets; the universal targets shape muscle and weight (their
    // average-average ones are empty: the base mesh is that build).
    applyTarget(mesh, root / "targets" / "macrodetails" / "caucasian-female-young.target", 1 - build.gender);
    applyTarget(mesh, root / "targets" / "macrodetails" / "caucasian-male-young.target", build.gender);
    const char* levels[3] = {"min", "average", "max"};
    for (int g = 0; g < 2; ++g) {
        double wg = g == 0 ? 1 - build.gender : build.gender;
        for (int m = 0; m < 3; ++m)
            for (int w = 0; w < 3; ++w) {
                double weight = wg * levelWeight(build.muscle, m) * levelWeight(build.weight, w);
                std::string name = std::string("universal-") + (g == 0 ? "female" : "male") + "-young-" + levels[m] + "muscle-" +
                                   levels[w] + "weight.target";
                applyTarget(mesh, root / "targets" / "macrodetails" / name, weight);
            }
    }
    mesh.normals.clear();
    return finish(std::move(mesh), "makehuman gender " + std::to_string(build.gender) + " muscle " + std::to_string(build.muscle) +
                                       " weight " + std::to_string(build.weight));
}

Subject smplSubject(const std::string& objPath) {
    io::ReadOptions options;
    options.up = io::UpAxis::Y;
    io::Mesh mesh = io::readMesh(objPath, options);
    mesh.normals.clear();
    return finish(std::move(mesh), "smpl " + fs::path(objPath).stem().string());
}

std::string findSharedData() {
    if (const char* env = std::getenv("SOMA_SHARED_DATA"))
        if (fs::is_directory(env)) return env;
    for (fs::path dir = fs::current_path(); !dir.empty(); dir = dir.parent_path()) {
        fs::path candidate = dir / ".." / "shared" / "data";
        if (fs::is_directory(candidate)) return fs::weakly_canonical(candidate).string();
        if (dir == dir.root_path()) break;
    }
    return {};
}

} // namespace soma::hw
