// measure.trunk_profiles' plausibility checks (nodes/measure/plausibility.h): the adult ranges
// flag no more than 0.1% of the ANSUR II soldiers (a survey independent of our bodies), and each
// kind of wrong value a bad surface gives is named.
#include "nodes/measure/plausibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace soma;

namespace {

constexpr double kPi = 3.14159265358979323846;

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
    for (const measure::Implausible& x : measure::implausibleValues(s.d, s.profile, s.stature, s.volume)) out += x.measure + ": " + x.reason + "\n";
    return out;
}

TEST(Plausibility, AnOrdinaryWomanPasses) { EXPECT_EQ(flags(plausible()), ""); }

TEST(Plausibility, EachKindOfWrongValueIsNamed) {
    Subject s = plausible();
    s.d.waistGirth = 0.022; // the 22 mm waist a ballooned scan gave
    EXPECT_NE(flags(s).find("waist_girth: waist_girth 0.022 m is 0.0133 x the stature's measure"), std::string::npos) << flags(s);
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

} // namespace
