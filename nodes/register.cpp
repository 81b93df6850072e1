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

namespace soma::nodes {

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
    r.inspectors[".csv"] = [](const std::filesystem::path& file) {
        return file.string() + ":\n" + describeTable(readTableCsv(file)); // errors name file:line
    };
    r.inspectors[".vdb"] = [](const std::filesystem::path& file) { return vdb::describeGrids(file); };
    for (const char* ext : {".ply", ".obj", ".off", ".stl", ".xyz"})
        r.inspectors[ext] = [](const std::filesystem::path& file) {
            return file.string() + ":\n" + describeMesh(io::readMesh(file.string()));
        };
}

void registerAll(graph::Registries& r) {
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
    registerLinesNodes(r);
    registerLandmarkNodes(r);
    registerStandardMeasureNodes(r);
    registerStatsNodes(r);
    registerValidateCommand(r);
}

} // namespace soma::nodes
