#include "tests/nodes/clean/synthetic_scan.h"

#include "io/mesh_io.h"
#include "geometry/mesh_geometry.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <random>

namespace soma::test {

std::string sharedData() {
#ifdef SOMA_SHARED_DATA_DIR
    return SOMA_SHARED_DATA_DIR;
#else
    return "../shared/data";
#endif
}

io::Mesh subdivide(const io::Mesh& mesh, int levels) {
    io::Mesh m = mesh;
    m.normals.clear(), m.gray.clear(), m.labels.clear(), m.scalars.clear();
    for (int l = 0; l < levels; ++l) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
        auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
            auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            io::Vec3f p;
            for (int k = 0; k < 3; ++k) p[k] = 0.5f * (m.positions[a][k] + m.positions[b][k]);
            m.positions.push_back(p);
            return mid[key] = std::uint32_t(m.positions.size() - 1);
        };
        std::vector<io::Triangle> out;
        for (const io::Triangle& t : m.triangles) {
            std::uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
            out.push_back({t[0], ab, ca}), out.push_back({ab, t[1], bc}), out.push_back({ca, bc, t[2]}),
                out.push_back({ab, bc, ca});
        }
        m.triangles.swap(out);
    }
    return m;
}

namespace {

void bounds(const io::Mesh& m, io::Vec3f& lo, io::Vec3f& hi) {
    lo = hi = m.positions.front();
    for (const io::Vec3f& p : m.positions)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
}

float dist(const io::Vec3f& a, const io::Vec3f& b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

std::uint32_t addVertex(io::Mesh& m, const io::Vec3f& p) {
    m.positions.push_back(p);
    return std::uint32_t(m.positions.size() - 1);
}

} // namespace

SyntheticScan makeScan(const io::Mesh& source, const ScanDefects& d) {
    SyntheticScan out;
    out.truth = subdivide(source, d.subdivisions);
    const io::Mesh& truth = out.truth;
    std::mt19937 rng(d.seed);
    io::Vec3f lo, hi;
    bounds(truth, lo, hi);
    // Skin: noisy copy, minus holes.
    io::Mesh scan = truth;
    std::vector<io::Vec3f> normals = geometry::vertexNormals(truth);
    std::normal_distribution<float> noise(0.0f, float(d.noise));
    for (std::size_t v = 0; v < scan.positions.size(); ++v) {
        float e = d.noise > 0 ? noise(rng) : 0.0f;
        for (int k = 0; k < 3; ++k) scan.positions[v][k] += e * normals[v][k];
    }
    std::vector<io::Vec3f> centres;
    std::uniform_int_distribution<std::size_t> anyVertex(0, truth.vertexCount() - 1);
    for (int h = 0; h < d.holes; ++h) centres.push_back(truth.positions[anyVertex(rng)]);
    std::vector<io::Triangle> kept;
    for (const io::Triangle& t : scan.triangles) {
        io::Vec3f c{};
        for (int k = 0; k < 3; ++k)
            c[k] = (truth.positions[t[0]][k] + truth.positions[t[1]][k] + truth.positions[t[2]][k]) / 3;
        bool cut = false;
        for (const io::Vec3f& h : centres) cut = cut || dist(c, h) < d.holeRadius;
        if (d.cutSoles && c[2] < lo[2] + 0.01f && geometry::triangleNormal(truth, t)[2] < -0.5f) cut = true;
        if (d.topCut > 0 && c[2] > hi[2] - d.topCut) cut = true;
        if (!cut) kept.push_back(t);
    }
    scan.triangles.swap(kept);
    scan = geometry::compactMesh(scan, std::vector<bool>(scan.vertexCount(), true),
                                 std::vector<bool>(scan.triangleCount(), true), true);
    out.skinVertices = scan.vertexCount();
    // Seams: vertices on a plane duplicated for the triangles on one side.
    if (d.seams) {
        float cx = 0.5f * (lo[0] + hi[0]);
        std::map<std::uint32_t, std::uint32_t> copy;
        for (io::Triangle& t : scan.triangles) {
            float c = (scan.positions[t[0]][0] + scan.positions[t[1]][0] + scan.positions[t[2]][0]) / 3;
            if (c < cx) continue;
            for (std::uint32_t& v : t)
                if (scan.positions[v][0] < cx + 0.004f && scan.positions[v][0] >= cx - 0.004f) {
                    auto it = copy.find(v);
                    if (it == copy.end()) it = copy.emplace(v, geometry::duplicateVertex(scan, v)).first;
                    v = it->second;
                }
        }
    }
    // A doubled layer: a patch copied half a millimetre outward.
    if (d.layer) {
        io::Vec3f centre = truth.positions[anyVertex(rng)];
        std::map<std::uint32_t, std::uint32_t> copy;
        std::vector<io::Vec3f> scanNormals = geometry::vertexNormals(scan);
        std::size_t n = scan.triangles.size();
        for (std::size_t i = 0; i < n; ++i) {
            io::Triangle t = scan.triangles[i];
            if (dist(scan.positions[t[0]], centre) > 0.03f) continue;
            io::Triangle u;
            for (int k = 0; k < 3; ++k) {
                auto it = copy.find(t[k]);
                if (it == copy.end()) {
                    io::Vec3f p = scan.positions[t[k]];
                    for (int j = 0; j < 3; ++j) p[j] += 0.0005f * scanNormals[t[k]][j];
                    it = copy.emplace(t[k], addVertex(scan, p)).first;
                }
                u[k] = it->second;
            }
            scan.triangles.push_back(u);
        }
    }
    if (d.floor) {
        const float step = 0.02f, half = 0.5f;
        float cx = 0.5f * (lo[0] + hi[0]), cy = 0.5f * (lo[1] + hi[1]);
        int n = int(2 * half / step);
        std::uint32_t first = std::uint32_t(scan.positions.size());
        std::normal_distribution<float> floorNoise(0.0f, 0.0005f);
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i)
                addVertex(scan, {cx - half + i * step, cy - half + j * step, lo[2] + floorNoise(rng)});
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                std::uint32_t a = first + j * (n + 1) + i, b = a + 1, c = a + n + 1, e = c + 1;
                scan.triangles.push_back({a, b, e}), scan.triangles.push_back({a, e, c});
            }
    }
    std::uniform_real_distribution<float> ux(lo[0] - 0.2f, hi[0] + 0.2f), uy(lo[1] - 0.2f, hi[1] + 0.2f),
        uz(lo[2] + 0.05f, hi[2] + 0.2f);
    for (std::size_t i = 0; i < d.outliers; ++i) addVertex(scan, {ux(rng), uy(rng), uz(rng)});
    for (std::size_t i = 0; i < d.fragments; ++i) {
        io::Vec3f p{ux(rng), uy(rng), uz(rng)};
        std::uint32_t a = addVertex(scan, p), b = addVertex(scan, {p[0] + 0.004f, p[1], p[2]}),
                      c = addVertex(scan, {p[0], p[1] + 0.004f, p[2]});
        scan.triangles.push_back({a, b, c});
    }
    out.scan = std::move(scan);
    return out;
}

io::Mesh makeHumanBody() {
    std::string file = sharedData() + "/makehuman/base.obj";
    if (!std::filesystem::exists(file)) return {};
    io::ReadOptions options;
    options.units = io::LengthUnit::Decimetre;
    options.up = io::UpAxis::Y;
    options.objGroups = {"body"};
    io::Mesh body = io::readMesh(file, options);
    body = geometry::compactMesh(body, std::vector<bool>(body.vertexCount(), true),
                                 std::vector<bool>(body.triangleCount(), true), true);
    body.normals.clear(), body.gray.clear(), body.labels.clear(), body.scalars.clear();
    float zmin = INFINITY;
    for (const io::Vec3f& p : body.positions) zmin = std::min(zmin, p[2]);
    for (io::Vec3f& p : body.positions) p[2] -= zmin;
    return body;
}

} // namespace soma::test
