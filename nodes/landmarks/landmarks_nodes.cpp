// landmarks.markers, landmarks.label, landmarks.file: the graph side of nodes/landmarks.
#include "graph/node.h"
#include "graph/registry.h"
#include "nodes/landmarks/landmark_sets.h"
#include "nodes/landmarks/marker_detection.h"
#include "nodes/values/landmarks_value.h"
#include "nodes/values/mesh_value.h"
#include "nodes/values/table_value.h"

#include <cmath>
#include <cstdio>

namespace soma::nodes {
namespace {

using graph::ComputeContext;
using graph::NodeBuilder;
using graph::NodeError;

std::string markerName(std::size_t i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "marker_%03zu", i);
    return buf;
}

void declareMarkers(NodeBuilder& b) {
    b.doc("Finds the dark skin markers in a scan's gray levels: one surface point per marker (sub-millimetre area-weighted centroid).")
        .version(1)
        .compute([](ComputeContext& ctx) {
            landmarks::MarkerParameters mp;
            mp.darkRatio = ctx.params().number("dark_ratio");
            mp.markerDiameter = ctx.params().number("marker_diameter");
            mp.mergeDistance = 0.75 * mp.markerDiameter;
            mp.toneInner = 1.2 * mp.markerDiameter, mp.toneOuter = 3 * mp.markerDiameter;
            landmarks::MarkerDetection found;
            try {
                found = landmarks::detectMarkers(ctx.input<MeshValue>("mesh")->mesh(), mp);
            } catch (const std::invalid_argument& e) {
                throw NodeError(e.what());
            }
            std::vector<NamedPoint> points;
            std::vector<std::string> names;
            std::vector<double> area, contrast, views, merged;
            for (std::size_t i = 0; i < found.markers.size(); ++i) {
                const landmarks::Marker& m = found.markers[i];
                points.push_back({markerName(i), m.position, LandmarkSource::Marker});
                names.push_back(markerName(i)), area.push_back(m.area * 1e6), contrast.push_back(m.contrast);
                views.push_back(double(m.views)), merged.push_back(m.merged ? 1 : 0);
                if (m.merged) ctx.warn(markerName(i) + " is larger than one dot: two markers touching, or a dark patch");
            }
            Table t;
            t.addText("marker", names).addNumbers("area", "mm2", area).addNumbers("contrast", "", contrast).addNumbers("views", "", views)
                .addNumbers("merged", "", merged);
            ctx.setOutput("markers", std::make_shared<LandmarksValue>(std::move(points)));
            ctx.setOutput("report", std::make_shared<TableValue>(std::move(t)));
        });
    b.input("mesh", "Mesh").doc("a scan with gray levels (floor points, scalar 'floor', are skipped)");
    b.output("markers", "Landmarks").doc("marker_000 ... top to bottom, source: marker");
    b.output("report", "Table").doc("per marker: area (mm2), contrast, views merged, merged flag");
    b.number("dark_ratio", 0.5).range(0.05, 0.95).doc("dark: gray below this times the local skin tone");
    b.number("marker_diameter", 0.01).range(0.002, 0.05).unit("m").doc("expected dot diameter");
}

std::vector<landmarks::NamedPosition> named(const LandmarksValue& v) {
    std::vector<landmarks::NamedPosition> out;
    for (const NamedPoint& p : v.points()) out.push_back({p.name, p.position});
    return out;
}

void declareLabel(NodeBuilder& b) {
    b.doc("Names markers by the nearest expected landmark position (truth or a template on the body), with a confidence.")
        .version(1)
        .compute([](ComputeContext& ctx) {
            auto markers = ctx.input<LandmarksValue>("markers");
            std::vector<std::array<double, 3>> positions;
            for (const NamedPoint& p : markers->points()) positions.push_back(p.position);
            landmarks::LabelParameters lp;
            lp.maxDistance = ctx.params().number("max_distance");
            lp.sigma = ctx.params().number("sigma");
            landmarks::Labelling l = landmarks::labelMarkers(positions, named(*ctx.input<LandmarksValue>("expected")), lp);
            std::vector<NamedPoint> out;
            std::vector<std::string> names, status;
            std::vector<double> distance, confidence;
            for (const landmarks::LabelledMarker& m : l.assigned) {
                out.push_back({m.name, positions[m.marker], LandmarkSource::Marker});
                names.push_back(m.name), status.push_back("found"), distance.push_back(m.distance * 1e3), confidence.push_back(m.confidence);
            }
            for (const std::string& n : l.missing) {
                names.push_back(n), status.push_back("missing: no marker within max_distance"), distance.push_back(NAN), confidence.push_back(0);
                ctx.warn("no marker found for landmark '" + n + "'");
            }
            for (std::size_t m : l.unassigned) {
                names.push_back(markers->points()[m].name), status.push_back("unassigned: near no expected landmark");
                distance.push_back(NAN), confidence.push_back(0);
            }
            Table t;
            t.addText("landmark", names).addText("status", status).addNumbers("distance", "mm", distance).addNumbers("confidence", "", confidence);
            ctx.setOutput("landmarks", std::make_shared<LandmarksValue>(std::move(out)));
            ctx.setOutput("report", std::make_shared<TableValue>(std::move(t)));
        });
    b.input("markers", "Landmarks").doc("unnamed markers (landmarks.markers)");
    b.input("expected", "Landmarks").doc("expected positions by name (acquire.virtual's truth, or a template placed on the body)");
    b.output("landmarks", "Landmarks").doc("named markers");
    b.output("report", "Table").doc("per landmark: found/missing/unassigned, distance (mm), confidence");
    b.number("max_distance", 0.05).range(0.001, 0.5).unit("m").doc("farther markers stay unnamed");
    b.number("sigma", 0.02).range(0.001, 0.5).unit("m").doc("distance scale of the confidence");
}

void declareFile(NodeBuilder& b) {
    b.doc("Reads landmarks a user placed: CSV (name,x,y,z), JSON, or CAESAR .lnd; unknown names are kept with a warning.")
        .version(1)
        .compute([](ComputeContext& ctx) {
            landmarks::LandmarkFile f;
            try {
                f = landmarks::readLandmarkFile(ctx.path("path").string(), ctx.params().text("units"));
            } catch (const std::runtime_error& e) {
                throw NodeError(e.what());
            }
            for (const std::string& w : f.warnings) ctx.warn(w);
            std::vector<NamedPoint> out;
            for (const landmarks::NamedPosition& p : f.points) out.push_back({p.name, p.position, LandmarkSource::Manual});
            ctx.setOutput("landmarks", std::make_shared<LandmarksValue>(std::move(out)));
        });
    b.output("landmarks", "Landmarks").doc("metres, source: manual");
    b.path("path").doc(".csv, .json or .lnd; its content enters the cache key");
    b.choice("units", "mm", {"mm", "cm", "dm", "m"}).doc("coordinate unit (a CSV header 'x [cm]' or JSON 'units' overrides; .lnd is mm)");
}

} // namespace

void registerLandmarkNodes(graph::Registries& r) {
    r.nodes.add("landmarks.markers", declareMarkers);
    r.nodes.add("landmarks.label", declareLabel);
    r.nodes.add("landmarks.file", declareFile);
}

} // namespace soma::nodes
