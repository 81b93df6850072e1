#pragma once
// Synthetic scans with known truth, until the virtual scanner (hw/scanner) lands: a closed
// truth mesh, densified, then given the defects a body scanner produces.
#include "io/mesh.h"

#include <string>

namespace soma::test {

struct ScanDefects {
    int subdivisions = 1;       ///< midpoint subdivisions of the truth (scanner density)
    double noise = 0.0003;      ///< m, Gaussian along the normal
    int holes = 4;              ///< round holes at random vertices
    double holeRadius = 0.02;   ///< m
    bool cutSoles = true;       ///< remove downward triangles at the bottom (feet on a floor)
    double topCut = 0.0;        ///< m: remove triangles this close to the top (0: none)
    bool floor = true;          ///< a 1 m x 1 m floor grid at the truth's lowest z
    std::size_t outliers = 300; ///< isolated points in the enlarged bounding box
    std::size_t fragments = 10; ///< floating single triangles
    bool layer = true;          ///< a doubled patch 0.5 mm off the surface
    bool seams = true;          ///< split vertices along a plane (welding must join them)
    unsigned seed = 7;
};

struct SyntheticScan {
    io::Mesh truth; ///< closed, noise free, the same geometry as the source
    io::Mesh scan;
    std::size_t skinVertices = 0; ///< scan vertices that come from the truth surface
};

io::Mesh subdivide(const io::Mesh& mesh, int levels);
SyntheticScan makeScan(const io::Mesh& truth, const ScanDefects& defects);
/// MakeHuman base mesh (body group, dm, y up) standing on z = 0; empty when ../shared/data is absent.
io::Mesh makeHumanBody();
std::string sharedData();

} // namespace soma::test
