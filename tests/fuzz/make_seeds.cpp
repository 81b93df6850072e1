// Writes the fuzzers' seed corpus (small valid files of each format, each prefixed by an
// options byte) and libFuzzer dictionaries: make_seeds OUT_DIR -> OUT_DIR/seeds/<fmt>/,
// OUT_DIR/corpus/<fmt>/ (empty, for libFuzzer to grow) and OUT_DIR/<fmt>.dict.

#include "io/mesh_io.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

using namespace soma::io;
namespace fs = std::filesystem;

namespace {

Mesh tetrahedron() {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    m.normals = {{0, 0, -1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    m.gray = {0, 0.25f, 0.5f, 1};
    m.labels = {0, 1, 2, 3};
    m.scalars["curvature"] = {0.1f, 0.2f, 0.3f, 0.4f};
    return m;
}

const std::map<std::string, std::vector<std::string>> textSeeds = {
    {"ply",
     {"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty list uchar int extra\n"
      "element face 1\nproperty list uchar int vertex_indices\nelement edge 1\nproperty int a\n"
      "end_header\n0 0 0 1 2 3 0\n1 0 0 4 5 6 1 9\n1 1 0 7 8 9 0\n0 1 0 1 1 1 0\n4 0 1 2 3\n5\n",
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\nproperty double z\n"
      "property float intensity\nproperty float quality\nproperty int label\nend_header\n"
      "1 2 3 0.5 7 1\n4 5 6 0.25 8 2\n"}},
    {"obj",
     {"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1 0.5 0.5 0.5\nvt 0 0\nvn 0 0 1\n"
      "g body\nf 1/1/1 2/1/1 3/1/1\ng hair skirt\nf -5//1 -3//1 -2//1 -1//1\no other\nf 1 2 5\n"}},
    {"off",
     {"OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n4 0 1 2 3\n",
      "COFF 3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n",
      "NOFF\n# normals\n3 1 3\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2 0.5 0.5 0.5\n"}},
    {"stl",
     {"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
      "endfacet\nendsolid t\n"}},
    {"xyz", {"1 2 3\n4 5 6\n# comment\n7 8 9\n", "1 2 3 0 0 1\n4 5 6 0 1 0\n"}},
};

const std::map<std::string, std::vector<std::string>> dictionaries = {
    {"ply",
     {"ply",
      "format",
      "ascii",
      "binary_little_endian",
      "binary_big_endian",
      "1.0",
      "element",
      "property",
      "list",
      "vertex",
      "face",
      "end_header",
      "comment",
      "char",
      "uchar",
      "short",
      "ushort",
      "int",
      "uint",
      "float",
      "double",
      "vertex_indices",
      "vertex_index",
      "x",
      "y",
      "z",
      "nx",
      "ny",
      "nz",
      "gray",
      "intensity",
      "quality",
      "red",
      "green",
      "blue",
      "label",
      "nan",
      "inf"}},
    {"obj", {"v ", "vt ", "vn ", "f ", "g ", "o ", "body", "/", "//", "-1", "nan", "#"}},
    {"off", {"OFF", "COFF", "NOFF", "STOFF", "CNOFF", "#", "nan", "255"}},
    {"stl", {"solid", "facet", "normal", "outer", "loop", "vertex", "endloop", "endfacet", "endsolid", "nan"}},
    {"xyz", {"nan", "inf", "#", "1e38"}},
};

void put(const fs::path& file, const std::string& bytes) { std::ofstream(file, std::ios::binary) << bytes; }

/// Each seed appears with a few option bytes, so y-up, units and dropping are all exercised.
void putSeed(const fs::path& dir, const std::string& name, const std::string& bytes) {
    for (const unsigned char flags : {0x00, 0x07, 0x11})
        put(dir / (name + "_" + std::to_string(flags)), std::string(1, char(flags)) + bytes);
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
        return 2;
    }
    const fs::path out = argv[1];
    for (const auto& [format, texts] : textSeeds) {
        const fs::path dir = out / "seeds" / format;
        fs::create_directories(dir);
        fs::create_directories(out / "corpus" / format);
        for (std::size_t i = 0; i < texts.size(); ++i) putSeed(dir, "text" + std::to_string(i), texts[i]);
        if (format == "ply" || format == "obj" || format == "stl")
            putSeed(dir, "written", writeMeshToMemory("seed." + format, tetrahedron()));
        std::string dict;
        for (const std::string& word : dictionaries.at(format)) dict += "\"" + word + "\"\n";
        put(out / (format + ".dict"), dict);
    }
    return 0;
}
