#include "nodes/segment/frame_table.h"

#include <cmath>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>

namespace soma::segment {

namespace {

void addVector(nodes::Table& t, const std::string& name, const Vec3& v, const std::string& unit) {
    t.addNumbers(name + "_x", unit, {v.x()})
        .addNumbers(name + "_y", unit, {v.y()})
        .addNumbers(name + "_z", unit, {v.z()});
}

Vec3 vectorOf(const nodes::Table& t, const std::string& name) {
    return {t.numbers(name + "_x").at(0), t.numbers(name + "_y").at(0), t.numbers(name + "_z").at(0)};
}

} // namespace

nodes::Table frameTable(const BodySegmentation& body) {
    const TrunkFrame& f = body.frame;
    nodes::Table t;
    addVector(t, "origin", f.origin, "m");
    addVector(t, "axis", f.axis, "");
    addVector(t, "anterior", f.anterior, "");
    addVector(t, "left", f.left, "");
    t.addNumbers("crotch", "m", {f.crotch}).addNumbers("axilla", "m", {f.axilla});
    t.addNumbers("shoulder", "m", {f.shoulder}).addNumbers("neck", "m", {f.neck});
    t.addNumbers("lateral_half_width", "m", {f.lateralHalfWidth}).addNumbers("stature", "m", {f.stature});
    t.addNumbers("reliable", "", {body.reliable ? 1.0 : 0.0});
    std::string issues;
    for (const auto& i : body.issues) issues += (issues.empty() ? "" : "; ") + i;
    t.addText("issues", {issues});
    return t;
}

TrunkFrame frameFromTable(const nodes::Table& t) {
    if (t.rowCount() != 1) throw std::invalid_argument("a trunk frame table has one row");
    TrunkFrame f;
    f.origin = vectorOf(t, "origin"), f.axis = vectorOf(t, "axis").normalized();
    f.anterior = vectorOf(t, "anterior").normalized(), f.left = vectorOf(t, "left").normalized();
    f.crotch = t.numbers("crotch")[0], f.axilla = t.numbers("axilla")[0];
    f.shoulder = t.numbers("shoulder")[0], f.neck = t.numbers("neck")[0];
    f.lateralHalfWidth = t.numbers("lateral_half_width")[0], f.stature = t.numbers("stature")[0];
    return f;
}

bool frameReliable(const nodes::Table& t) { return t.has("reliable") && t.numbers("reliable").at(0) == 1.0; }
std::string frameIssues(const nodes::Table& t) { return t.has("issues") ? t.text("issues").at(0) : std::string(); }

double floorHeightFromCleanReport(const nodes::Table& report) {
    if (!report.has("step") || !report.has("note"))
        throw std::invalid_argument("expected clean.scan's report (columns step and note), got a table without them");
    const auto& steps = report.text("step");
    const auto& notes = report.text("note");
    for (std::size_t row = 0; row < steps.size(); ++row) {
        if (steps[row] != "floor") continue;
        const std::string& note = notes[row];
        const std::string prefix = "plane z = ";
        if (note.rfind("no floor", 0) == 0) return std::numeric_limits<double>::quiet_NaN();
        double z = 0;
        std::istringstream in(note.substr(note.rfind(prefix, 0) == 0 ? prefix.size() : 0));
        in.imbue(std::locale::classic());
        if (note.rfind(prefix, 0) != 0 || !(in >> z) || !std::isfinite(z))
            throw std::invalid_argument("clean.scan report row " + std::to_string(row + 1) +
                                        " (floor): expected a note \"plane z = Z m, ...\", got \"" + note + "\"");
        return z;
    }
    return std::numeric_limits<double>::quiet_NaN();
}

} // namespace soma::segment
