#include "nodes/register.h"

#include "io/mesh_io.h"
#include "nodes/values/grid_stack_value.h"
#include "nodes/values/document_value.h"
#include "nodes/values/graph_value.h"
#include "nodes/values/grid_value.h"
#include "nodes/values/landmarks_value.h"
#include "nodes/values/mesh_stats.h"
#include "nodes/values/mesh_value.h"
#include "nodes/values/points_value.h"
#include "nodes/values/table_value.h"
#include "vdb/grid_io.h"

#include <CGAL/version.h>
#include <fmt/format.h>
#include <Eigen/Core>
#include <fftw3.h>
#include <openvdb/version.h>

namespace soma::nodes {

namespace {

// A mesh as the file route reads it: in metres and z up, the units and axis guessed unless given.
// A shape no unit makes a human body (an armadillo, a part) is shown in the file's own numbers.
std::string inspectMesh(const std::filesystem::path& file, const graph::InspectOptions& o) {
    io::ReadOptions read;
    read.units = io::parseLengthUnit(o.units.empty() ? "auto" : o.units);
    read.up = io::parseUpAxis(o.up.empty() ? "auto" : o.up);
    io::FileFrame frame;
    io::Mesh mesh;
    std::string note;
    try {
        mesh = io::readMesh(file.string(), read, &frame);
    } catch (const io::MeshIoError& e) {
        if (read.units != io::LengthUnit::Auto) throw;
        read.units = io::LengthUnit::Metre;
        mesh = io::readMesh(file.string(), read, &frame); // a damaged file throws here, naming the element
        frame.unitsReason =
            std::string("no unit makes it a standing body, so the file's numbers are shown as metres (") + e.what() +
            ")";
    }
    note = fmt::format("  read as units {} ({}), up {} ({}); shown in metres, z up{}\n",
                       io::lengthUnitName(frame.units), frame.unitsReason, io::upAxisName(frame.up), frame.upReason,
                       frame.confident ? "" : "; the guess has thin margins: give --units and --up");
    return file.string() + ":\n" + note + describeMesh(mesh);
}

} // namespace

void registerValueTypes(graph::Registries& r) {
    vdb::initialize();
    r.values.add(meshValueType());
    r.values.add(gridValueType());
    r.values.add(landmarksValueType());
    r.values.add(gridStackValueType());
    r.values.add(tableValueType());
    r.values.add(graphValueType());
    r.values.add(documentValueType());
    r.values.add(pointsValueType());
    auto noFrame = [](const std::filesystem::path& file, const graph::InspectOptions& o) {
        if (!o.units.empty() || !o.up.empty())
            throw std::invalid_argument(file.string() + ": --units and --up are for meshes, not " +
                                        file.extension().string() + " files");
    };
    r.inspectors[".csv"] = [noFrame](const std::filesystem::path& file, const graph::InspectOptions& o) {
        noFrame(file, o);
        return file.string() + ":\n" + describeTable(readTableCsv(file)); // errors name file:line
    };
    r.inspectors[".vdb"] = [noFrame](const std::filesystem::path& file, const graph::InspectOptions& o) {
        noFrame(file, o);
        return vdb::describeGrids(file);
    };
    for (const char* ext : {".ply", ".obj", ".off", ".stl", ".xyz"}) r.inspectors[ext] = inspectMesh;
}

void registerAll(graph::Registries& r) {
    r.build.libraries.insert(
        r.build.libraries.begin(),
        {
            {"OpenVDB", OPENVDB_LIBRARY_VERSION_STRING},
            {"CGAL", CGAL_VERSION_STR},
            {"Eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                          std::to_string(EIGEN_MINOR_VERSION)},
            {"FFTW", fftw_version}, // "fftw-3.3.10-sse2-avx": the one linked, not compiled against
        });
    registerValueTypes(r);
    registerIoNodes(r);
    registerVdbNodes(r);
    registerAcquireNodes(r);
    registerAcquireScanNodes(r);
    registerCleanNodes(r);
    registerRemeshNodes(r);
    registerAptNodes(r);
    registerSegmentNodes(r);
    registerMeasureNodes(r);
    registerCassNodes(r);
    registerFastMarchingNodes(r);
    registerRsgNodes(r);
    registerLinesNodes(r);
    registerLandmarkNodes(r);
    registerFitNodes(r);
    registerStandardMeasureNodes(r);
    registerStatsNodes(r);
    registerValidateCommand(r);
    registerCohortCommand(r);
    registerServeCommand(r);
    registerRetrieveCommand(r);
}

} // namespace soma::nodes
