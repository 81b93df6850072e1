// The C++ half of the peer comparison (remesh_peers.sh): makes the shared inputs, runs our
// remeshers, and scores any result against the truth, so every tool is judged by one ruler.
//   remesh_tool make-scan DIR            DIR/truth.ply, DIR/scan.ply, DIR/cleaned.ply (with normals)
//   remesh_tool ours poisson|vdb IN OUT [VOXEL_M [ZERO_STEPS [RADIUS_EDGE_RATIO]]]  remesh IN into OUT
//                                        (Poisson: contouring voxel, Newton steps onto the zero and the
//                                        refinement's radius-edge bound, else the node's defaults)
//   remesh_tool compare RESULT TRUTH [SCAN]  accuracy figures as JSON on stdout; with SCAN, "measured"
//                                        is recomputed for any result as the nodes flag it (within
//                                        support_distance, 4 mm, of the scan), so peers without the
//                                        flag get the same measured/filled split as ours
#include "tests/nodes/clean/synthetic_scan.h"

#include "io/mesh_io.h"
#include "geometry/mesh_geometry.h"
#include "nodes/clean/scan_cleaning.h"
#include "geometry/surface_distance.h"
#include "nodes/remesh/remesh_common.h"
#include "nodes/remesh/surface_quality.h"
#include "vdb/grid_io.h"

#include <filesystem>
#include <iostream>

using namespace soma;

int main(int argc, char** argv) {
    try {
        std::string command = argc > 1 ? argv[1] : "";
        if (command == "make-scan" && argc == 3) {
            std::filesystem::create_directories(argv[2]);
            std::string dir = argv[2];
            io::Mesh body = test::makeHumanBody();
            if (body.positions.empty()) throw std::runtime_error("needs ../shared/data/makehuman/base.obj");
            test::ScanDefects d;
            d.subdivisions = 2; // ~210k vertices: scanner density
            test::SyntheticScan s = test::makeScan(body, d);
            io::Mesh cleaned = clean::cleanScan(s.scan, clean::CleanOptions{}).mesh;
            cleaned.normals = geometry::vertexNormals(cleaned);
            io::writeMesh(dir + "/truth.ply", s.truth);
            io::writeMesh(dir + "/scan.ply", s.scan);
            io::writeMesh(dir + "/cleaned.ply", cleaned);
            std::cout << cleaned.vertexCount() << " cleaned vertices\n";
            return 0;
        }
        if (command == "ours" && argc >= 5 && argc <= 8) {
            vdb::initialize();
            io::Mesh scan = io::readMesh(argv[3]);
            std::string kind = argv[2];
            remesh::PoissonRemeshOptions poisson;
            if (argc >= 6) poisson.contour.voxel = std::stod(argv[5]);
            if (argc >= 7) poisson.contour.zeroSteps = std::stoi(argv[6]);
            if (argc == 8) poisson.solver.radiusEdgeRatio = std::stod(argv[7]);
            remesh::RemeshResult r = kind == "poisson" ? remesh::remeshPoisson(scan, poisson)
                                                       : remesh::remeshVdb(scan, remesh::VdbRemeshOptions{});
            io::writeMesh(argv[4], r.mesh);
            return 0;
        }
        if (command == "compare" && (argc == 4 || argc == 5)) {
            io::Mesh result = io::readMesh(argv[2]), truth = io::readMesh(argv[3]);
            if (argc == 5) {
                const std::vector<double> toScan =
                    geometry::SurfaceDistance(io::readMesh(argv[4]), 12).distances(result.positions);
                std::vector<float>& measured = result.scalars[remesh::kMeasuredScalar];
                measured.resize(result.vertexCount());
                for (std::size_t v = 0; v < toScan.size(); ++v)
                    measured[v] = toScan[v] <= remesh::FinishOptions{}.fidelity.supportDistance ? 1.0f : 0.0f;
            }
            std::cout << remesh::accuracyJson(remesh::compareToTruth(result, truth)) << "\n";
            return 0;
        }
        std::cerr << "usage: remesh_tool make-scan DIR | ours poisson|vdb IN OUT [VOXEL_M [ZERO_STEPS "
                     "[RADIUS_EDGE_RATIO]]] | compare RESULT TRUTH [SCAN]\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "remesh_tool: " << e.what() << "\n";
        return 1;
    }
}
