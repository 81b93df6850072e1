// The Table port value: exact round trip through its disk form, and damaged files rejected.
#include "nodes/values/table_value.h"

#include "tests/nodes/stats/support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

using namespace soma;
using nodes::Table;
namespace fs = std::filesystem;

namespace {

// Values that a printf("%.6g") or a locale-dependent writer would not bring back.
Table awkwardTable() {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Table t;
    t.addText("subject", {"007", "S, 2", "say \"hi\"", "two\nlines", "", "NA"});
    t.addNumbers("waist", "cm", {0.1, 1.0 / 3.0, -0.0, 1e-310, nan, 82.299999999999997});
    t.addNumbers("count", "", {1, 2, 3, 4, 5, 1e17});
    t.addNumbers("extremes", "kg/m^2",
                 {std::numeric_limits<double>::max(), -std::numeric_limits<double>::infinity(),
                  std::numeric_limits<double>::denorm_min(), nan, 6.02214076e23, -1e-5});
    t.addNumbers("ratio [x]", "", {1, 2, 3, 4, 5, 6}); // a unitless name that looks like it has a unit
    t.addText(" padded ", {" a", "b ", "c", "d", "e", "f"});
    return t;
}

fs::path freshDir(const std::string& name) {
    fs::path dir = fs::path(stats::test::tempDir()) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void expectRejected(const std::string& csv, const std::string& where) {
    fs::path dir = freshDir("damaged");
    std::ofstream(dir / "t.csv", std::ios::binary) << csv;
    try {
        nodes::tableValueType().load(dir, "t");
        ADD_FAILURE() << "accepted damaged CSV:\n" << csv;
    } catch (const graph::ValueLoadError& e) {
        EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
    }
}

} // namespace

TEST(TableValue, RoundTripIsExactThroughTheDiskForm) {
    const Table table = awkwardTable();
    fs::path dir = freshDir("roundtrip");
    graph::ValueType type = nodes::tableValueType();
    nodes::TableValue value(table);
    std::vector<std::string> files = type.save(value, dir, "out");
    ASSERT_EQ(files, (std::vector<std::string>{"out.csv", "out.json"}));
    auto loaded = graph::valueAs<nodes::TableValue>(type.load(dir, "out"));
    EXPECT_TRUE(loaded->table() == table);
    EXPECT_EQ(loaded->contentHash(), value.contentHash());
    // Bit-exact, including the sign of zero and a subnormal.
    EXPECT_TRUE(std::signbit(loaded->table().numbers("waist")[2]));
    EXPECT_EQ(loaded->table().numbers("waist")[3], 1e-310);
    EXPECT_EQ(loaded->table().column("ratio [x]").unit, "");
    EXPECT_EQ(loaded->table().column("waist").unit, "cm");
    EXPECT_TRUE(loaded->table().column("subject").isText); // "007" stays text

    std::ifstream csv(dir / "out.csv");
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header, "subject,waist [cm],count,extremes [kg/m^2],ratio [x] [],\" padded \"");
    nlohmann::json json = nlohmann::json::parse(std::ifstream(dir / "out.json"));
    EXPECT_EQ(json["rows"], 6);
    EXPECT_EQ(json["columns"][1]["unit"], "cm");
    EXPECT_TRUE(json["columns"][1]["values"][4].is_null());
}

TEST(TableValue, HashSeesEveryCellAndUnit) {
    const Table a = awkwardTable();
    Table b;
    b.addNumbers("waist", "cm", {1, 2});
    Table c;
    c.addNumbers("waist", "mm", {1, 2});
    Table d;
    d.addNumbers("waist", "cm", {1, 2.0000000000000004});
    nodes::TableValue va(a), vb(b), vc(c), vd(d);
    EXPECT_NE(vb.contentHash(), vc.contentHash());
    EXPECT_NE(vb.contentHash(), vd.contentHash());
    EXPECT_EQ(nodes::TableValue(awkwardTable()).contentHash(), va.contentHash());
    EXPECT_EQ(va.summary(), "6 rows, 6 columns, 3 missing");
}

TEST(TableValue, DamagedCsvIsRejectedNamingFileAndLine) {
    expectRejected("a,b\n1,2\n3,4", "truncated"); // a write cut short
    expectRejected("a,b\n1,2\n3\n", "t.csv:3: expected 2 fields, got 1");
    expectRejected("a,b\n1,\"2\n", "t.csv:2: unterminated quoted field");
    expectRejected("a,a\n1,2\n", "t.csv:1: column name 'a' repeated");
    expectRejected("a,\n1,2\n", "t.csv:1: empty column name at position 2");
    expectRejected("a,b\n1,\"2\"x\n", "t.csv:2: text after a closing quote");
    expectRejected("a,b\n1,2\n\n3,4\n", "t.csv:3: blank line");
    expectRejected("", "truncated");
}

TEST(TableValue, ReadsLabCsvsWithMissingTokensAndInfersKinds) {
    std::istringstream in("id,waist [cm],sex,note\r\n1, 80.5 ,F,\n2,NA,M,x\n3,n/a,F,\n\n4,,M,\"\"\n");
    nodes::CsvSource source;
    Table t = nodes::parseTableCsv(in, "lab.csv", &source);
    ASSERT_EQ(t.rowCount(), 4u);
    EXPECT_FALSE(t.column("id").isText);
    EXPECT_EQ(t.numbers("waist")[0], 80.5);
    EXPECT_EQ(t.column("waist").missingCount(), 3u);
    EXPECT_TRUE(t.column("sex").isText);
    EXPECT_TRUE(t.column("note").isText);
    EXPECT_EQ(source.rowLines, (std::vector<std::size_t>{2, 3, 4, 6}));
    EXPECT_EQ(source.where(3), "lab.csv:6");
}

TEST(TableValue, ApiRejectsInconsistentColumns) {
    Table t;
    t.addNumbers("a", "cm", {1, 2, 3});
    EXPECT_THROW(t.addNumbers("b", "", {1, 2}), std::invalid_argument);
    EXPECT_THROW(t.addNumbers("a", "", {1, 2, 3}), std::invalid_argument);
    EXPECT_THROW(t.addNumbers("c", "c[m]", {1, 2, 3}), std::invalid_argument);
    EXPECT_THROW(t.addText("", {"x", "y", "z"}), std::invalid_argument);
    EXPECT_THROW(t.text("a"), std::invalid_argument);
    try {
        t.column("nope");
        ADD_FAILURE();
    } catch (const std::out_of_range& e) {
        EXPECT_NE(std::string(e.what()).find("'nope' (columns: a)"), std::string::npos) << e.what();
    }
    EXPECT_EQ(t.rowCount(), 3u);
    EXPECT_EQ(nodes::describeTable(t), "3 rows, 1 columns\n  a                        cm       number 0 missing\n");
}
