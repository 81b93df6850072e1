// measure.standard: the thesis's Table 1 measurements from landmarks on a labelled mesh.
#include "graph/node.h"
#include "graph/registry.h"
#include "nodes/measure/standard_measures.h"
#include "nodes/values/document_value.h"
#include "nodes/values/landmarks_value.h"
#include "nodes/values/mesh_value.h"
#include "nodes/values/table_value.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>

namespace soma::nodes {
namespace {

using graph::ComputeContext;
using graph::NodeBuilder;

std::vector<const measure::Definition*> selected(const std::string& ids) {
    std::vector<const measure::Definition*> out;
    const std::vector<measure::Definition>& all = measure::table1Definitions();
    if (ids.empty()) {
        for (const measure::Definition& d : all) out.push_back(&d);
        return out;
    }
    std::stringstream ss(ids);
    for (std::string id; std::getline(ss, id, ',');) {
        auto it = std::find_if(all.begin(), all.end(), [&](const measure::Definition& d) { return d.id == id; });
        if (it == all.end()) {
            std::vector<std::string> names;
            for (const measure::Definition& d : all) names.push_back(d.id);
            std::string near = graph::nearestName(id, names);
            throw graph::NodeError("unknown measurement '" + id + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
        }
        out.push_back(&*it);
    }
    return out;
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : " ") + x;
    return s;
}

void declareStandard(NodeBuilder& b) {
    b.doc("The thesis's Table 1 anthropometric measurements (girths as a tape, heights, lengths, breadths) from named landmarks on a body-part-labelled mesh.")
        .version(2) // 2: trunk sections keep every trunk cluster
        .compute([](ComputeContext& ctx) {
            const io::Mesh& mesh = ctx.input<MeshValue>("mesh")->mesh();
            std::map<std::string, measure::Point> lm;
            for (const NamedPoint& p : ctx.input<LandmarksValue>("landmarks")->points()) lm[p.name] = p.position;
            if (mesh.labels.size() != mesh.vertexCount()) ctx.warn("mesh has no body-part labels: sections may include other parts");
            measure::BodyFrame frame = measure::bodyFrame(lm);
            Table row, details;
            row.addText("subject", {ctx.params().text("subject")});
            std::vector<std::string> ids, names, groups, used, status;
            std::vector<double> values, gaps, allowed;
            nlohmann::json geometry = nlohmann::json::object();
            for (const measure::Definition* d : selected(ctx.params().text("measurements"))) {
                measure::Result r = measure::measure(*d, mesh, lm, frame);
                row.addNumbers(d->id, "mm", {r.value * 1e3});
                ids.push_back(d->id), names.push_back(d->table1), groups.push_back(d->group), used.push_back(joined(r.landmarksUsed));
                status.push_back(r.missingReason.empty() ? "measured" : "missing: " + r.missingReason);
                values.push_back(r.value * 1e3), gaps.push_back(r.bridgedGap * 1e3), allowed.push_back(d->allowableError * 1e3);
                geometry[d->id] = {{"value_mm", std::isnan(r.value) ? nlohmann::json() : nlohmann::json(r.value * 1e3)},
                                   {"landmarks", r.landmarksUsed}, {"points_m", r.geometry}, {"status", status.back()}};
            }
            details.addText("id", ids).addText("table1", names).addText("group", groups).addNumbers("value", "mm", values)
                .addText("landmarks", used).addText("status", status).addNumbers("longest_span", "mm", gaps)
                .addNumbers("allowable_error", "mm", allowed);
            ctx.setOutput("table", std::make_shared<TableValue>(std::move(row)));
            ctx.setOutput("details", std::make_shared<TableValue>(std::move(details)));
            ctx.setOutput("geometry", std::make_shared<DocumentValue>("txt", geometry.dump(1)));
        });
    b.input("mesh", "Mesh").doc("watertight or scan mesh, m, z up, floor z = 0, per-vertex body-part labels (1 head .. 6 right leg)");
    b.input("landmarks", "Landmarks").doc("named landmarks (truth, landmarks.label or landmarks.file)");
    b.output("table", "Table").doc("one row: subject, then one column per measurement in mm (empty when missing)");
    b.output("details", "Table").doc("one row per measurement: id, Table 1 name, value, landmarks used, status or reason, longest hull span, ISO 20685-1 allowable error");
    b.output("geometry", "Document").doc("JSON text (a .txt Document: the type has no json format): per measurement the section hull or the end points (m), for display");
    b.text("subject", "subject").doc("the row's subject id");
    b.text("measurements", "").doc("comma-separated ids (empty: all 28)");
}

} // namespace

void registerStandardMeasureNodes(graph::Registries& r) { r.nodes.add("measure.standard", declareStandard); }

} // namespace soma::nodes
