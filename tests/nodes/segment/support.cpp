#include "tests/nodes/segment/support.h"

#include "hw/subjects/mesh_subjects.h"
#include "io/mesh_io.h"
#include "nodes/segment/body_segmentation.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

namespace soma::test {

std::string sharedData(const std::string& relative) {
    std::string path = std::string(SOMA_SHARED_DATA) + "/" + relative;
    return std::filesystem::exists(path) ? path : std::string();
}

namespace {

std::int32_t partOfBone(const std::string& bone, const nlohmann::json& bones) {
    using namespace soma::segment;
    for (std::string b = bone; !b.empty();) {
        bool left = b.size() > 2 && b.substr(b.size() - 2) == ".L",
             right = b.size() > 2 && b.substr(b.size() - 2) == ".R";
        auto starts = [&](const char* prefix) { return b.rfind(prefix, 0) == 0; };
        if ((left || right) && (starts("shoulder01") || starts("upperarm") || starts("lowerarm") || starts("wrist") ||
                                starts("finger") || starts("metacarpal")))
            return left ? kArmLeft : kArmRight;
        if ((left || right) && (starts("upperleg") || starts("lowerleg") || starts("foot") || starts("toe")))
            return left ? kLegLeft : kLegRight;
        if (starts("neck") || b == "head") return kHead;
        if (b == "root" || starts("spine") || starts("clavicle") || starts("pelvis") || starts("breast")) return kTrunk;
        const auto& parent = bones.at(b).at("parent");
        b = parent.is_null() ? std::string() : parent.get<std::string>();
    }
    return kUnlabelled;
}

std::vector<std::int32_t> rigLabels(std::size_t vertices) {
    std::ifstream skel(sharedData("makehuman/rigs/default.mhskel")),
        weights(sharedData("makehuman/rigs/default_weights.mhw"));
    nlohmann::json s = nlohmann::json::parse(skel), w = nlohmann::json::parse(weights);
    std::vector<std::map<std::int32_t, double>> votes(vertices);
    for (const auto& [bone, pairs] : w.at("weights").items()) {
        std::int32_t part = partOfBone(bone, s.at("bones"));
        for (const auto& pair : pairs) {
            auto v = pair.at(0).get<std::size_t>();
            if (v < vertices) votes[v][part] += pair.at(1).get<double>();
        }
    }
    std::vector<std::int32_t> labels(vertices, 0);
    for (std::size_t v = 0; v < vertices; ++v) {
        double best = 0;
        for (auto [part, weight] : votes[v])
            if (weight > best) best = weight, labels[v] = part;
    }
    return labels;
}

} // namespace

std::optional<MakeHumanBody> makeHuman(const std::vector<std::pair<std::string, double>>& targets) {
    std::string base = sharedData("makehuman/base.obj");
    if (base.empty() || sharedData("makehuman/rigs/default_weights.mhw").empty()) return std::nullopt;
    io::ReadOptions options;
    options.units = io::LengthUnit::Decimetre,
    options.up = io::UpAxis::Y; // all groups: the rig's joints are helper vertices
    io::Mesh mesh = io::readMesh(base, options);
    for (const auto& [name, weight] : targets) // dm, y up -> m, z up, as the reader converts
        hw::applyMakeHumanTarget(mesh.positions, sharedData("makehuman/targets/" + name + ".target"), weight);
    constexpr std::size_t kBodyVertices = 13380; // README: the body group is the first 13,380 vertices
    std::ifstream skel(sharedData("makehuman/rigs/default.mhskel"));
    nlohmann::json joints = nlohmann::json::parse(skel).at("joints");
    auto joint = [&](const std::string& name) {
        double x = 0, y = 0, z = 0;
        const auto& ids = joints.at(name);
        for (const auto& id : ids) {
            const auto& p = mesh.positions.at(id.get<std::size_t>());
            x += p[0], y += p[1], z += p[2];
        }
        double n = double(ids.size());
        return io::Vec3f{float(x / n), float(y / n), float(z / n)};
    };
    io::Vec3f hipL = joint("upperleg01.L____head"), hipR = joint("upperleg01.R____head"),
              neck = joint("neck01____head");
    MakeHumanBody body;
    body.mesh.positions.assign(mesh.positions.begin(), mesh.positions.begin() + kBodyVertices);
    for (const auto& t : mesh.triangles)
        if (t[0] < kBodyVertices && t[1] < kBodyVertices && t[2] < kBodyVertices) body.mesh.triangles.push_back(t);
    float floor = 1e9f;
    for (const auto& p : body.mesh.positions) floor = std::min(floor, p[2]);
    for (auto& p : body.mesh.positions) p[2] -= floor;
    body.hipJoints = {(hipL[0] + hipR[0]) / 2, (hipL[1] + hipR[1]) / 2, (hipL[2] + hipR[2]) / 2 - floor};
    body.neckJoint = {neck[0], neck[1], neck[2] - floor};
    body.mesh.labels = rigLabels(kBodyVertices);
    return body;
}

io::Mesh rotatedAboutX(io::Mesh mesh, double degrees) {
    double t = degrees * 3.14159265358979 / 180, c = std::cos(t), s = std::sin(t);
    for (auto& p : mesh.positions) {
        double y = p[1], z = p[2];
        p[1] = float(c * y - s * z), p[2] = float(s * y + c * z);
    }
    return mesh;
}

} // namespace soma::test
