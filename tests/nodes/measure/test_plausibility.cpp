// measure.trunk_profiles' plausibility checks (nodes/measure/plausibility.h): the adult ranges
// flag no more than 0.1% of the ANSUR II soldiers (a survey independent of our bodies), and each
// kind of wrong value a bad surface gives is named.
#include "nodes/measure/plausibility.h"
#include "geometry/constants.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace soma;

namespace {

using soma::geometry::kPi;

/// A round trunk section every 5 mm, whose tape is `girth`.
measure::TrunkProfile roundProfile(double girth, double height) {
    measure::TrunkProfile p;
    p.step = 0.005;
    for (double s = 0.0025; s < height; s += p.step) {
        measure::TrunkSlice x;
        x.s = s, x.circumference = girth, x.ap = x.lateral = girth / kPi;
        p.slices.push_back(x);
    }
    return p;
}

struct Subject {
    measure::TrunkDescriptors d;
    measure::TrunkProfile profile;
    double stature = 1.65, volume = 0.065;
};

Subject plausible() {
    Subject s;
    s.d.waistGirth = 0.78, s.d.hipGirth = 1.0, s.d.trunkHeight = 0.58;
    s.d.hipLevel = 0.08, s.d.waistLevel = 0.25;
    s.profile = roundProfile(0.78, 0.58);
    return s;
}

std::string flags(const Subject& s) {
    std::string out;
    for (const measure::Implausible& x : measure::implausibleValues(s.d, s.profile, s.stature, s.volume))
        out += x.measure + ": " + x.reason + "\n";
    return out;
}

TEST(Plausibility, AnOrdinaryWomanPasses) { EXPECT_EQ(flags(plausible()), ""); }

TEST(Plausibility, EachKindOfWrongValueIsNamed) {
    Subject s = plausible();
    s.d.waistGirth = 0.022; // the 22 mm waist a ballooned scan gave
    EXPECT_NE(flags(s).find("waist_girth: waist_girth 0.022 m is 0.0133 x the stature's measure"), std::string::npos)
        << flags(s);
    s = plausible(), s.stature = 0.52;
    EXPECT_NE(flags(s).find("stature 0.52 m is outside an adult stature"), std::string::npos) << flags(s);
    s = plausible(), s.volume = 0.3;
    EXPECT_NE(flags(s).find("body_volume"), std::string::npos) << flags(s);
    s = plausible(), s.d.hipFill = 0.87, s.d.hipGirth = 1.3; // a tape around legs set apart
    EXPECT_NE(flags(s).find("spans a gap between the legs: the section fills 87%"), std::string::npos) << flags(s);
    s = plausible(), s.d.waistLevel = 0.05;
    EXPECT_NE(flags(s).find("not above the hip"), std::string::npos) << flags(s);
    s = plausible(), s.profile = roundProfile(1.5, 0.58); // a tape of 1.5 m around a 0.25 m section
    for (auto& x : s.profile.slices) x.ap = x.lateral = 0.25;
    EXPECT_NE(flags(s).find("does not fit its diameters"), std::string::npos) << flags(s);
}

/// ANSUR II columns by name, for each subject of one file (mm; weightkg in 0.1 kg).
std::vector<std::map<std::string, double>> readAnsur(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> names;
    std::stringstream header(line);
    for (std::string n; std::getline(header, n, ',');) names.push_back(n);
    std::vector<std::map<std::string, double>> rows;
    while (std::getline(in, line)) {
        std::stringstream cells(line);
        std::map<std::string, double> row;
        std::size_t i = 0;
        for (std::string c; std::getline(cells, c, ',') && i < names.size(); ++i) row[names[i]] = std::atof(c.c_str());
        rows.push_back(std::move(row));
    }
    return rows;
}

TEST(Plausibility, FlagsNoMoreThanATenthOfAPercentOfAnsurII) {
    const std::string dir = std::string(SOMA_SHARED_DATA) + "/population/";
    if (!std::filesystem::exists(dir + "ANSUR_II_MALE_Public.csv")) GTEST_SKIP() << "shared data absent: " << dir;
    std::size_t subjects = 0, flagged = 0;
    for (const char* file : {"ANSUR_II_MALE_Public.csv", "ANSUR_II_FEMALE_Public.csv"})
        for (const auto& r : readAnsur(dir + file)) {
            Subject s;
            s.stature = r.at("stature") / 1000;
            s.d.waistGirth = r.at("waistcircumference") / 1000, s.d.hipGirth = r.at("buttockcircumference") / 1000;
            s.d.trunkHeight = (r.at("acromialheight") - r.at("crotchheight")) / 1000;
            s.d.hipLevel = 0.1 * s.d.trunkHeight, s.d.waistLevel = 0.45 * s.d.trunkHeight;
            s.volume = r.at("weightkg") / 10 / 1030; // a mid-range body density, kg/m^3
            s.profile = roundProfile(s.d.waistGirth, s.d.trunkHeight);
            ++subjects, flagged += !measure::implausibleValues(s.d, s.profile, s.stature, s.volume).empty();
        }
    EXPECT_EQ(subjects, 6068u);
    RecordProperty("flagged", int(flagged));
    EXPECT_LE(double(flagged), 0.001 * double(subjects)) << flagged << " of " << subjects << " soldiers flagged";
}

/// measure.standard's values for one ANSUR II soldier (m): the survey's columns that match
/// Table 1 (scripts/plausibility_ranges.py's mapping; relaxed arm and forearm from the flexed
/// ones, mid-thigh between thigh and lower thigh, the iliac spine from the crest).
std::map<std::string, double> ansurTable1(const std::map<std::string, double>& r) {
    auto mm = [&](const char* c) { return r.at(c) / 1000; };
    return {{"head_girth", mm("headcircumference")},
            {"neck_girth", mm("neckcircumference")},
            {"arm_girth_relaxed", mm("bicepscircumferenceflexed")},
            {"forearm_girth", mm("forearmcircumferenceflexed")},
            {"wrist_girth", mm("wristcircumference")},
            {"chest_girth", mm("chestcircumference")},
            {"waist_girth", mm("waistcircumference")},
            {"hip_girth", mm("buttockcircumference")},
            {"mid_thigh_girth", (mm("thighcircumference") + mm("lowerthighcircumference")) / 2},
            {"calf_girth", mm("calfcircumference")},
            {"ankle_girth", mm("anklecircumference")},
            {"acromion_radiale_length", mm("acromionradialelength")},
            {"radiale_stylion_length", mm("radialestylionlength")},
            {"midstylion_dactylion_length", mm("handlength")},
            {"iliospinale_height", mm("iliocristaleheight")},
            {"trochanterion_height", mm("trochanterionheight")},
            {"trochanterion_tibiale_length", mm("trochanterionheight") - mm("tibialheight")},
            {"tibiale_height", mm("tibialheight")},
            {"tibiale_sphyrion_length", mm("tibialheight") - mm("lateralmalleolusheight")},
            {"foot_length", mm("footlength")},
            {"biacromial_breadth", mm("biacromialbreadth")},
            {"biiliocristal_breadth", mm("bicristalbreadth")},
            {"chest_breadth", mm("chestbreadth")},
            {"chest_depth", mm("chestdepth")},
            {"bimalleolar_breadth", mm("bimalleolarbreadth")}};
}

TEST(Plausibility, Table1ChecksFlagNoAnsurIISoldier) {
    const std::string dir = std::string(SOMA_SHARED_DATA) + "/population/";
    if (!std::filesystem::exists(dir + "ANSUR_II_MALE_Public.csv")) GTEST_SKIP() << "shared data absent: " << dir;
    std::size_t subjects = 0, flagged = 0;
    std::string first;
    for (const char* file : {"ANSUR_II_MALE_Public.csv", "ANSUR_II_FEMALE_Public.csv"})
        for (const auto& r : readAnsur(dir + file)) {
            const auto bad = measure::implausibleTable1(ansurTable1(r), {}, r.at("stature") / 1000);
            ++subjects, flagged += !bad.empty();
            if (!bad.empty() && first.empty()) first = bad.front().reason;
        }
    EXPECT_EQ(subjects, 6068u);
    EXPECT_EQ(flagged, 0u) << first;
}

/// A 1.70 m body whose Table 1 values sit in the middle of every range (m).
std::map<std::string, double> middleBody() {
    std::map<std::string, double> v;
    const double stature = 1.7;
    const std::map<std::string, std::pair<double, double>> ranges = {{"head_girth", {0.2458, 0.4505}},
                                                                     {"neck_girth", {0.149, 0.3294}},
                                                                     {"arm_girth_relaxed", {0.09928, 0.3101}},
                                                                     {"forearm_girth", {0.101, 0.2526}},
                                                                     {"wrist_girth", {0.07126, 0.1349}},
                                                                     {"chest_girth", {0.3901, 0.8789}},
                                                                     {"waist_girth", {0.3075, 0.8619}},
                                                                     {"hip_girth", {0.3978, 0.8884}},
                                                                     {"mid_thigh_girth", {0.1701, 0.5087}},
                                                                     {"calf_girth", {0.1474, 0.3279}},
                                                                     {"ankle_girth", {0.08593, 0.1979}},
                                                                     {"acromion_radiale_length", {0.146, 0.2429}},
                                                                     {"radiale_stylion_length", {0.1108, 0.2022}},
                                                                     {"midstylion_dactylion_length", {0.08273, 0.1467}},
                                                                     {"iliospinale_height", {0.4516, 0.7193}},
                                                                     {"trochanterion_height", {0.397, 0.6528}},
                                                                     {"trochanterion_tibiale_length", {0.1781, 0.3492}},
                                                                     {"tibiale_height", {0.2038, 0.3415}},
                                                                     {"tibiale_sphyrion_length", {0.1597, 0.3116}},
                                                                     {"foot_length", {0.1156, 0.2001}}};
    for (const auto& [id, r] : ranges) v[id] = stature * (r.first + r.second) / 2;
    return v;
}

std::string table1Flags(const std::map<std::string, double>& v,
                        const std::map<std::string, std::vector<measure::Point>>& hulls = {}) {
    std::string all;
    for (const auto& f : measure::implausibleTable1(v, hulls, 1.7)) all += f.reason + "\n";
    return all;
}

TEST(Plausibility, Table1ValueNoAdultHasOrThatContradictsTheBodyIsNamed) {
    EXPECT_EQ(table1Flags(middleBody()), "");
    auto v = middleBody();
    v["waist_girth"] = 0.022; // the real scan's 22 mm waist
    EXPECT_NE(
        table1Flags(v).find("waist_girth 22.0 mm is 0.0129 x the stature (1.700 m), outside the adult 0.3075-0.8619"),
        std::string::npos)
        << table1Flags(v);
    v = middleBody(), v["wrist_girth"] = 0.2, v["forearm_girth"] = 0.18; // both in range, the wrist thicker
    EXPECT_NE(table1Flags(v).find("wrist_girth 200.0 mm is not under forearm_girth 180.0 mm"), std::string::npos)
        << table1Flags(v);
    v = middleBody(), v["trochanterion_tibiale_length"] = 0.6; // over twice the heights' difference
    EXPECT_NE(table1Flags(v).find("does not fit the heights' difference"), std::string::npos) << table1Flags(v);
    v = middleBody(), v["midstylion_dactylion_length"] = NAN; // missing: skipped, no sum
    EXPECT_EQ(table1Flags(v), "");
    // A 64-gon of radius 6 cm: a tape of 2 pi r fits it; 0.3 m (in the calf's range) cannot go
    // around a section 12 cm wide (pi x 12 cm = 0.377 m at least).
    std::vector<measure::Point> circle;
    for (int i = 0; i < 64; ++i)
        circle.push_back({0.06 * std::cos(2 * kPi * i / 64), 0.06 * std::sin(2 * kPi * i / 64), 0.4});
    v = middleBody(), v["calf_girth"] = 2 * kPi * 0.06;
    EXPECT_EQ(table1Flags(v, {{"calf_girth", circle}}), "");
    v["calf_girth"] = 0.3;
    EXPECT_NE(table1Flags(v, {{"calf_girth", circle}})
                  .find("calf_girth 300.0 mm does not fit its section (120.0 mm across at most"),
              std::string::npos)
        << table1Flags(v, {{"calf_girth", circle}});
}

} // namespace
