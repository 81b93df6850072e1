// measure.standard: the thesis's Table 1 measurements from landmarks on a labelled mesh.
#include "nodes/register.h"
#include "nodes/measure/plausibility.h"
#include "nodes/measure/standard_measures.h"
#include "nodes/values/document_value.h"
#include "nodes/values/landmarks_value.h"
#include "nodes/values/mesh_value.h"
#include "nodes/values/table_value.h"

#include <nlohmann/json.hpp>

#include <cmath>

namespace soma::nodes {
namespace {

/// The definition named `id` in Table 1 or the surface lengths (static lists), or nullptr.
const measure::Definition* findDefinition(const std::string& id) {
    for (const auto* list : {&measure::table1Definitions(), &measure::surfaceLengthDefinitions()})
        for (const measure::Definition& d : *list)
            if (d.id == id) return &d;
    return nullptr;
}

/// Empty: the Table 1 list; else the named ids, from Table 1 or the surface lengths.
std::vector<const measure::Definition*> selected(const std::vector<std::string>& ids) {
    std::vector<const measure::Definition*> out;
    if (ids.empty()) {
        for (const measure::Definition& d : measure::table1Definitions()) out.push_back(&d);
        return out;
    }
    for (const std::string& id : ids) {
        if (!findDefinition(id)) {
            std::vector<std::string> names;
            for (const auto* list : {&measure::table1Definitions(), &measure::surfaceLengthDefinitions()})
                for (const measure::Definition& d : *list) names.push_back(d.id);
            std::string near = graph::nearestName(id, names);
            throw graph::NodeError("unknown measurement '" + id + "'" +
                                   (near.empty() ? "" : " (did you mean '" + near + "'?)"));
        }
        out.push_back(findDefinition(id));
    }
    return out;
}

/// `tilts`: "id=front:side" items (degrees), each naming a section measurement.
std::map<std::string, measure::PlaneTilt> parseTilts(const std::vector<std::string>& items) {
    std::map<std::string, measure::PlaneTilt> out;
    for (const std::string& item : items) {
        const std::size_t eq = item.find('='), colon = item.find(':', eq == std::string::npos ? 0 : eq);
        const std::string id = item.substr(0, eq);
        const measure::Definition* d = eq == std::string::npos ? nullptr : findDefinition(id);
        measure::PlaneTilt t;
        try {
            std::size_t used = 0;
            const std::string front = item.substr(eq + 1, colon - eq - 1);
            t.front = std::stod(front, &used);
            if (used != front.size()) throw std::invalid_argument(front);
            if (colon != std::string::npos) {
                const std::string side = item.substr(colon + 1);
                t.side = std::stod(side, &used);
                if (used != side.size()) throw std::invalid_argument(side);
            }
        } catch (const std::exception&) {
            throw graph::NodeError("tilts: '" + item + "': expected id=front:side in degrees");
        }
        if (!d || !measure::hasSectionPlane(d->kind))
            throw graph::NodeError("tilts: '" + id + "' is no section measurement (a girth or a section breadth)");
        if (!(std::abs(t.front) <= t.kMaxDegrees && std::abs(t.side) <= t.kMaxDegrees))
            throw graph::NodeError("tilts: '" + item + "': at most 45 degrees either way");
        out[id] = t;
    }
    return out;
}

/// "bridged" when the section or path runs over hole filling or jumps a hole, else "ok".
std::string qcFlag(const measure::Result& r) { return r.bridgedLength > 0 ? "bridged" : "ok"; }

std::string shapeOf(const measure::Definition& d) {
    switch (d.kind) {
    case measure::Kind::Height:
    case measure::Kind::Distance:
    case measure::Kind::Breadth: return "ends";
    case measure::Kind::SurfaceLength: return "path";
    default: return "hull";
    }
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : " ") + x;
    return s;
}

void declareStandard(NodeBuilder& b) {
    b.doc("The thesis's Table 1 anthropometric measurements (girths as a tape, heights, lengths, breadths) from named "
          "landmarks on a body-part-labelled mesh.")
        .version(10) // 10: a part's run wholly on fill is not that part's; history: docs/CHANGES.md
        .compute([](ComputeContext& ctx) {
            const io::Mesh& mesh = ctx.input<MeshValue>("mesh")->mesh();
            std::map<std::string, measure::Point> lm;
            std::map<std::string, LandmarkSource> sourceOf;
            for (const NamedPoint& p : ctx.input<LandmarksValue>("landmarks")->points())
                lm[p.name] = p.position, sourceOf[p.name] = p.source;
            // "acromion_r fitted, elbow_r marker": where each landmark a value rests on came from.
            auto sources = [&](const std::vector<std::string>& names) {
                std::string s;
                for (const std::string& n : names)
                    if (sourceOf.count(n)) s += (s.empty() ? "" : ", ") + n + " " + landmarkSourceName(sourceOf[n]);
                return s;
            };
            if (mesh.labels.size() != mesh.vertexCount())
                ctx.warn("mesh has no body-part labels: sections may include other parts");
            measure::BodyFrame frame = measure::bodyFrame(lm);
            measure::GeodesicOptions geodesic;
            geodesic.method = measure::geodesicMethodFromName(ctx.params().text("geodesic"));
            measure::HoleModel holes =
                ctx.params().text("hole_model") == "ellipse" ? measure::HoleModel::Ellipse : measure::HoleModel::Fill;
            Table row, details;
            row.addText("subject", {ctx.params().text("subject")});
            std::vector<std::string> ids, names, groups, used, usedSources, status, qc;
            std::vector<double> values, gaps, bridged, allowed, refit;
            nlohmann::json geometry = nlohmann::json::object();
            std::map<std::string, double> measured;
            std::map<std::string, std::vector<measure::Point>> hulls;
            const std::vector<const measure::Definition*> wanted = selected(ctx.params().list("measurements"));
            const std::map<std::string, measure::PlaneTilt> tilts = parseTilts(ctx.params().list("tilts"));
            for (const measure::Definition* d : wanted) {
                ctx.progress(double(ids.size()) / wanted.size(), d->id);
                const auto tilt = tilts.find(d->id);
                measure::Result r = measure::measure(*d, mesh, lm, frame, geodesic, holes,
                                                     tilt == tilts.end() ? measure::PlaneTilt{} : tilt->second);
                row.addNumbers(d->id, "mm", {r.value * 1e3});
                ids.push_back(d->id), names.push_back(d->table1), groups.push_back(d->group),
                    used.push_back(joined(r.landmarksUsed)), usedSources.push_back(sources(r.landmarksUsed));
                status.push_back(r.missingReason.empty() ? "measured" : "missing: " + r.missingReason);
                values.push_back(r.value * 1e3), gaps.push_back(r.bridgedGap * 1e3),
                    allowed.push_back(d->allowableError * 1e3);
                bridged.push_back(r.bridgedLength * 1e3), qc.push_back(qcFlag(r)), refit.push_back(r.refitShift * 1e3);
                geometry[d->id] = {{"value_mm", std::isnan(r.value) ? nlohmann::json() : nlohmann::json(r.value * 1e3)},
                                   {"landmarks", r.landmarksUsed},
                                   {"points_m", r.geometry},
                                   {"status", status.back()},
                                   {"shape", shapeOf(*d)},
                                   {"longest_span_mm", r.bridgedGap * 1e3},
                                   {"bridged_length_mm", r.bridgedLength * 1e3},
                                   {"qc", qc.back()},
                                   {"refit_shift_mm", r.refitShift * 1e3}};
                measured[d->id] = r.value;
                if (d->kind == measure::Kind::Girth || d->kind == measure::Kind::MinGirth ||
                    d->kind == measure::Kind::MaxGirth)
                    hulls[d->id] = r.geometry; // a section breadth's hull is no tape's
            }
            // The floor is at z = 0 (the input's frame): the highest point is the stature.
            double stature = 0;
            for (const io::Vec3f& p : mesh.positions) stature = std::max(stature, double(p[2]));
            std::vector<std::string> implausible;
            for (const measure::Implausible& bad : measure::implausibleTable1(measured, hulls, stature)) {
                const std::size_t i = std::size_t(std::find(ids.begin(), ids.end(), bad.measure) - ids.begin());
                qc[i] = (qc[i].rfind("implausible: ", 0) == 0 ? qc[i] + "; " : "implausible: ") + bad.reason;
                geometry[bad.measure]["qc"] = qc[i];
                if (std::find(implausible.begin(), implausible.end(), bad.measure) == implausible.end())
                    implausible.push_back(bad.measure);
            }
            row.addText("implausible", {joined(implausible)});
            details.addText("id", ids)
                .addText("table1", names)
                .addText("group", groups)
                .addNumbers("value", "mm", values)
                .addText("landmarks", used)
                .addText("sources", usedSources)
                .addText("status", status)
                .addNumbers("longest_span", "mm", gaps)
                .addNumbers("allowable_error", "mm", allowed)
                .addNumbers("bridged_length", "mm", bridged)
                .addText("qc", qc)
                .addNumbers("refit_shift", "mm", refit);
            ctx.setOutput("table", std::make_shared<TableValue>(std::move(row)));
            ctx.setOutput("details", std::make_shared<TableValue>(withSubject(ctx.params().text("subject"), details)));
            ctx.setOutput("geometry", std::make_shared<DocumentValue>("txt", geometry.dump(1)));
        });
    b.input("mesh", "Mesh")
        .doc("watertight or scan mesh, m, z up, floor z = 0, per-vertex body-part labels (1 head .. 6 right leg)");
    b.input("landmarks", "Landmarks").doc("named landmarks (truth, landmarks.label or landmarks.file)");
    std::vector<std::string> measured = {"subject"};
    for (const measure::Definition& d : measure::table1Definitions()) measured.push_back(d.id);
    measured.push_back("implausible");
    b.output("table", "Table")
        .doc(
            "one row: subject, then one column per measurement in mm (empty when missing), then `implausible`: the ids "
            "whose value no adult has or that contradicts the body's other values (details' qc says why)")
        .summary(measured);
    b.output("details", "Table")
        .doc("one row per measurement: id, Table 1 name, value, landmarks used and where each came from (marker, "
             "automatic, fitted, manual, truth), status or reason, longest hull span, "
             "ISO 20685-1 allowable error, "
             "bridged length (section or path over hole filling or across holes), QC flag (ok, bridged, or "
             "implausible: the reasons, "
             "nodes/measure/plausibility.h) and refit shift (hole_model ellipse: "
             "the largest move of a filled section point onto the fitted ellipse)");
    b.output("geometry", "Document")
        .doc("JSON text (a .txt Document: the type has no json format): per measurement the section hull, the surface "
             "path or the end points (m), "
             "with its QC flag and bridged length, for display");
    b.text("subject", "subject").doc("the row's subject id");
    b.text("measurements", "")
        .doc("comma-separated ids of Table 1 or surface lengths (arm_length_surface, bust_point_to_bust_point_surface, "
             "shoulder_back_surface, front_rise_surface); empty: the 28 of Table 1");
    b.text("tilts", "")
        .doc("section planes turned by hand, comma-separated id=front:side in degrees (front: the tape's front "
             "below its back; side: its left below its right), e.g. waist_girth=5:0; soma serve writes them");
    b.choice("geodesic", "distance_map", {"distance_map", "heat", "exact"})
        .doc("surface lengths: distance_map (thesis: Dijkstra over 5 points per edge, jumps across holes; any mesh, "
             "~0.2% long), "
             "heat (CGAL heat method, closed meshes, ~1-2% short), exact (CGAL shortest paths, minutes on a body)");
    b.choice("hole_model", "ellipse", {"ellipse", "fill"})
        .doc("limb, head and neck sections over hole filling (`measured` < 0.5): ellipse (filled points moved onto the "
             "ellipse fitted to the "
             "section's measured skin, when it fits) or fill (the remesh's fill as it is; flatter than a limb where "
             "the scanner did not see)");
}

} // namespace

void registerStandardMeasureNodes(graph::Registries& r) {
    addFamily(r.nodes, "measure", {{"standard", declareStandard}});
}

} // namespace soma::nodes
