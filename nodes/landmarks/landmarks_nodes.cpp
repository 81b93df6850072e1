// landmarks.markers, landmarks.label, landmarks.file: the graph side of nodes/landmarks.
#include "nodes/register.h"
#include "nodes/landmarks/landmark_sets.h"
#include "nodes/landmarks/marker_detection.h"
#include "nodes/measure/standard_measures.h"
#include "nodes/values/landmarks_value.h"
#include "nodes/values/mesh_value.h"
#include "nodes/values/table_value.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace soma::nodes {
namespace {

/// A merged dot keeps a `_merged` suffix so that landmarks.label, which sees only names and
/// positions, can refuse to name it.
constexpr const char* kMergedSuffix = "_merged";

std::string markerName(std::size_t i, bool merged) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "marker_%03zu", i);
    return buf + std::string(merged ? kMergedSuffix : "");
}

bool isMergedMarker(const std::string& name) {
    const std::string suffix = kMergedSuffix;
    return name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void declareMarkers(NodeBuilder& b) {
    b.doc("Finds the dark skin markers in a scan's gray levels: one surface point per marker (sub-millimetre "
          "area-weighted centroid).")
        .version(3) // 3: the report's first column is the subject id; history: docs/CHANGES.md
        .compute([](ComputeContext& ctx) {
            landmarks::MarkerParameters mp;
            mp.darkRatio = ctx.params().number("dark_ratio");
            mp.markerDiameter = ctx.params().number("marker_diameter");
            mp.mergeDistance = 0.75 * mp.markerDiameter;
            mp.toneInner = 1.2 * mp.markerDiameter, mp.toneOuter = 3 * mp.markerDiameter;
            const landmarks::MarkerDetection found = asNodeError<std::invalid_argument>(
                [&] { return landmarks::detectMarkers(ctx.input<MeshValue>("mesh")->mesh(), mp); });
            std::vector<NamedPoint> points;
            std::vector<std::string> names;
            std::vector<double> area, contrast, views, merged;
            for (std::size_t i = 0; i < found.markers.size(); ++i) {
                const landmarks::Marker& m = found.markers[i];
                points.push_back({markerName(i, m.merged), m.position, LandmarkSource::Marker});
                names.push_back(markerName(i, m.merged)), area.push_back(m.area * 1e6), contrast.push_back(m.contrast);
                views.push_back(double(m.views)), merged.push_back(m.merged ? 1 : 0);
                if (m.merged)
                    ctx.warn(markerName(i, true) + " is larger than one dot: two markers touching, or a dark patch");
            }
            Table t;
            t.addText("marker", names)
                .addNumbers("area", "mm2", area)
                .addNumbers("contrast", "", contrast)
                .addNumbers("views", "", views)
                .addNumbers("merged", "", merged);
            ctx.setOutput("markers", std::make_shared<LandmarksValue>(std::move(points)));
            ctx.setOutput("report", std::make_shared<TableValue>(withSubject(ctx.params().text("subject"), t)));
        });
    b.input("mesh", "Mesh").doc("a scan with gray levels (floor points, scalar 'floor', are skipped)");
    b.output("markers", "Landmarks")
        .doc("marker_000 ... top to bottom, source: marker; a dot too large for one is marker_NNN_merged");
    b.output("report", "Table").doc("per marker: area (mm2), contrast, views merged, merged flag");
    b.number("dark_ratio", 0.5).range(0.05, 0.95).doc("dark: gray below this times the local skin tone");
    b.number("marker_diameter", 0.01).range(0.002, 0.05).unit("m").doc("expected dot diameter");
    declareSubject(b);
}

std::vector<landmarks::NamedPosition> named(const LandmarksValue& v) {
    std::vector<landmarks::NamedPosition> out;
    for (const NamedPoint& p : v.points()) out.push_back({p.name, p.position});
    return out;
}

/// The label node's report rows, built beside its output landmarks.
struct LabelReport {
    std::vector<std::string> names, status;
    std::vector<double> distance, confidence;
    void add(const std::string& name, const std::string& why, double mm, double c) {
        names.push_back(name), status.push_back(why), distance.push_back(mm), confidence.push_back(c);
    }
    Table table() const {
        Table t;
        t.addText("landmark", names)
            .addText("status", status)
            .addNumbers("distance", "mm", distance)
            .addNumbers("confidence", "", confidence);
        return t;
    }
};

/// Names still missing after the markers: stand-ins from the optional `automatic` input.
std::vector<std::string> fillFromAutomatic(ComputeContext& ctx, const std::vector<std::string>& missing,
                                           std::vector<NamedPoint>& out, LabelReport& report) {
    if (!ctx.hasInput("automatic")) return missing;
    std::vector<landmarks::NamedPosition> standIns =
        landmarks::automaticStandIns(missing, named(*ctx.input<LandmarksValue>("automatic")));
    std::vector<std::string> still;
    for (const std::string& n : missing) {
        auto it = std::find_if(standIns.begin(), standIns.end(),
                               [&](const landmarks::NamedPosition& p) { return p.name == n; });
        if (it == standIns.end()) {
            still.push_back(n);
            continue;
        }
        out.push_back({n, it->position, LandmarkSource::Automatic});
        report.add(n, "automatic: no marker, taken from the automatic landmarks", NAN, 0);
    }
    return still;
}

/// Names still missing after the markers and the stand-ins of the scan's own geometry: a fitted
/// template's landmarks (the optional `fitted` input, fit.body's), kept with their source.
std::vector<std::string> fillFromFitted(ComputeContext& ctx, const std::vector<std::string>& missing,
                                        std::vector<NamedPoint>& out, LabelReport& report) {
    if (!ctx.hasInput("fitted")) return missing;
    auto fitted = ctx.input<LandmarksValue>("fitted");
    std::vector<std::string> still;
    for (const std::string& n : missing) {
        const NamedPoint* p = fitted->find(n);
        if (!p) {
            still.push_back(n);
            continue;
        }
        out.push_back({n, p->position, p->source});
        report.add(n, std::string(landmarkSourceName(p->source)) + ": no marker, taken from the fitted template", NAN,
                   0);
    }
    return still;
}

/// Fingertips no marker gave (their dots face the floor): the arm's farthest point from the named
/// wrist on the optional segmented `body`; confidence from the distance to the expected point, as
/// for a marker.
std::vector<std::string> fillFromBody(ComputeContext& ctx, const std::vector<std::string>& missing,
                                      std::vector<NamedPoint>& out, LabelReport& report,
                                      const landmarks::LabelParameters& lp) {
    if (!ctx.hasInput("body")) return missing;
    std::vector<landmarks::NamedPosition> have, expected = named(*ctx.input<LandmarksValue>("expected"));
    for (const NamedPoint& p : out) have.push_back({p.name, p.position});
    std::vector<landmarks::NamedPosition> standIns =
        landmarks::dactylionStandIns(missing, ctx.input<MeshValue>("body")->mesh(), have);
    std::vector<std::string> still;
    for (const std::string& n : missing) {
        auto it = std::find_if(standIns.begin(), standIns.end(),
                               [&](const landmarks::NamedPosition& p) { return p.name == n; });
        auto want = std::find_if(expected.begin(), expected.end(),
                                 [&](const landmarks::NamedPosition& p) { return p.name == n; });
        if (it == standIns.end() || want == expected.end()) {
            still.push_back(n);
            continue;
        }
        double d = measure::distanceBetween(it->position, want->position);
        if (d > lp.maxDistance) {
            still.push_back(n);
            continue;
        }
        out.push_back({n, it->position, LandmarkSource::Automatic});
        report.add(n, "automatic: no marker, the arm's farthest point from the wrist on the segmented body", d * 1e3,
                   std::exp(-d * d / (2 * lp.sigma * lp.sigma)));
    }
    return still;
}

void declareLabel(NodeBuilder& b) {
    b.doc("Names markers by the nearest expected landmark position (truth or a template on the body), with a "
          "confidence; "
          "landmarks no marker gives may come from automatic ones (segment.body's crotch, axillae, head top as the "
          "vertex), "
          "dactylia from the segmented body, and the rest from a fitted template (fit.body).")
        .version(4) // 4: the report's first column is the subject id; history: docs/CHANGES.md
        .compute([](ComputeContext& ctx) {
            auto markers = ctx.input<LandmarksValue>("markers");
            std::vector<std::array<double, 3>> positions;
            std::vector<bool> merged;
            for (const NamedPoint& p : markers->points())
                positions.push_back(p.position), merged.push_back(isMergedMarker(p.name));
            landmarks::LabelParameters lp;
            lp.maxDistance = ctx.params().number("max_distance");
            lp.sigma = ctx.params().number("sigma");
            landmarks::Labelling l =
                landmarks::labelMarkers(positions, named(*ctx.input<LandmarksValue>("expected")), lp, merged);
            std::vector<NamedPoint> out;
            LabelReport report;
            for (const landmarks::LabelledMarker& m : l.assigned) {
                out.push_back({m.name, positions[m.marker], LandmarkSource::Marker});
                report.add(m.name, "found", m.distance * 1e3, m.confidence);
            }
            for (const std::string& n : l.merged) {
                report.add(n, "missing: its marker merged with another dot (position not trusted)", NAN, 0);
                ctx.warn("landmark '" + n + "': its marker is merged with another dot; not used");
            }
            for (const std::string& n :
                 fillFromFitted(ctx, fillFromBody(ctx, fillFromAutomatic(ctx, l.missing, out, report), out, report, lp),
                                out, report)) {
                report.add(n, "missing: no marker within max_distance", NAN, 0);
                ctx.warn("no marker found for landmark '" + n + "'");
            }
            for (std::size_t m : l.unassigned)
                report.add(markers->points()[m].name, "unassigned: near no expected landmark", NAN, 0);
            ctx.setOutput("landmarks", std::make_shared<LandmarksValue>(std::move(out)));
            ctx.setOutput("report",
                          std::make_shared<TableValue>(withSubject(ctx.params().text("subject"), report.table())));
        });
    b.input("markers", "Landmarks").doc("unnamed markers (landmarks.markers); names ending in _merged are never used");
    b.input("expected", "Landmarks")
        .doc("expected positions by name (acquire.virtual's truth, or a template placed on the body)");
    b.input("automatic", "Landmarks")
        .optional()
        .doc("stand-ins for names no marker gives (segment.body's landmarks; vertex <- head_top)");
    b.input("body", "Mesh")
        .optional()
        .doc("segmented body (segment.body's segments): dactylia no marker gives, the arm's farthest point from the "
             "wrist");
    b.input("fitted", "Landmarks")
        .optional()
        .doc("last stand-ins for names no marker, automatic landmark or the body gives (fit.body's landmarks)");
    b.output("landmarks", "Landmarks").doc("named markers, then automatic, body and fitted stand-ins");
    b.output("report", "Table").doc("per landmark: found/automatic/missing/unassigned, distance (mm), confidence");
    b.number("max_distance", 0.05).range(0.001, 0.5).unit("m").doc("farther markers stay unnamed");
    b.number("sigma", 0.02).range(0.001, 0.5).unit("m").doc("distance scale of the confidence");
    declareSubject(b);
}

void declareFile(NodeBuilder& b) {
    b.doc("Reads landmarks a user placed: CSV (name,x,y,z[,source]), JSON, or CAESAR .lnd; unknown names are kept "
          "with a warning.")
        .version(2) // 2: a CSV's source column is kept; history: docs/CHANGES.md
        .compute([](ComputeContext& ctx) {
            const landmarks::LandmarkFile f = asNodeError<std::runtime_error>(
                [&] { return landmarks::readLandmarkFile(ctx.path("path").string(), ctx.params().text("units")); });
            for (const std::string& w : f.warnings) ctx.warn(w);
            std::vector<NamedPoint> out;
            for (std::size_t i = 0; i < f.points.size(); ++i)
                out.push_back({f.points[i].name, f.points[i].position, f.sources[i].value_or(LandmarkSource::Manual)});
            ctx.setOutput("landmarks", std::make_shared<LandmarksValue>(std::move(out)));
        });
    b.output("landmarks", "Landmarks").doc("metres; source: the file's source column, else manual");
    b.path("path").doc(".csv, .json or .lnd; its content enters the cache key");
    b.choice("units", "mm", {"mm", "cm", "dm", "m"})
        .doc("coordinate unit (a CSV header 'x [cm]' or JSON 'units' overrides; .lnd is mm)");
}

} // namespace

void registerLandmarkNodes(graph::Registries& r) {
    addFamily(r.nodes, "landmarks", {{"markers", declareMarkers}, {"label", declareLabel}, {"file", declareFile}});
}

} // namespace soma::nodes
