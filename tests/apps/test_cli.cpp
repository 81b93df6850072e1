// The `soma` executable as a user runs it: exit codes, results, concurrent runs on one cache,
// and a process killed in the middle of a cache write.
#include "nodes/values/grid_value.h"
#include "tests/graph/per_test_dir.h"
#include "vdb/grid_io.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

extern char** environ;

namespace soma::test {
namespace {

namespace fs = std::filesystem;

struct Output {
    int rc;
    std::string out, err;
};

// Expects each of `parts` in `text` (what a command printed), showing the text where one is missing.
void expectSays(const std::string& text, std::initializer_list<std::string> parts) {
    for (const std::string& part : parts)
        EXPECT_NE(text.find(part), std::string::npos) << "no \"" << part << "\" in:\n" << text;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

const char* kPipeline = R"(pipeline: roundtrip
params: {voxel: 0.01}
nodes:
  shape:   {type: acquire.phantom, params: {shape: sphere, radius: 0.2, detail: 4}}
  sdf:     {type: vdb.mesh_to_sdf, in: {mesh: shape.mesh}, params: {voxel: "${voxel}"}}
  smooth:  {type: vdb.filter, in: {grid: sdf.sdf}}
  surface: {type: vdb.sdf_to_mesh, in: {sdf: smooth.grid}}
outputs: [smooth.grid, surface.mesh]
)";

class Cli : public ScratchDirTest {
protected:
    Cli() : ScratchDirTest("soma-cli-") {
        fs::create_directories(dir);
        std::ofstream(dir / "p.yaml") << kPipeline;
    }

    // Runs soma in `dir` with the given arguments (a shell fragment).
    Output soma(const std::string& args, const std::string& env = "") {
        static int n = 0;
        fs::path out = dir / ("out" + std::to_string(n) + ".txt"), err = dir / ("err" + std::to_string(n++) + ".txt");
        std::string cmd = "cd '" + dir.string() + "' && " + env + " '" SOMA_BINARY "' " + args + " >'" + out.string() +
                          "' 2>'" + err.string() + "'";
        int status = std::system(cmd.c_str());
        return {WEXITSTATUS(status), slurp(out), slurp(err)};
    }

    pid_t spawn(const std::vector<std::string>& args, const std::vector<std::string>& extraEnv = {}) {
        std::vector<std::string> all = {SOMA_BINARY};
        all.insert(all.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (std::string& a : all) argv.push_back(a.data());
        argv.push_back(nullptr);
        std::vector<std::string> envStore(extraEnv);
        for (char** e = environ; *e; ++e) envStore.push_back(*e);
        std::vector<char*> envp;
        for (std::string& e : envStore) envp.push_back(e.data());
        envp.push_back(nullptr);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
        posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
        pid_t pid = 0;
        fs::path cwd = fs::current_path();
        fs::current_path(dir);
        int rc = posix_spawn(&pid, SOMA_BINARY, &actions, nullptr, argv.data(), envp.data());
        fs::current_path(cwd);
        posix_spawn_file_actions_destroy(&actions);
        EXPECT_EQ(rc, 0);
        return pid;
    }

    static int wait(pid_t pid) {
        int status = 0;
        waitpid(pid, &status, 0);
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }

    std::size_t entries(const fs::path& cache) {
        std::size_t n = 0;
        for (auto& shard : fs::directory_iterator(cache / "objects"))
            for (auto& e : fs::directory_iterator(shard.path())) n += fs::exists(e.path() / "manifest.json");
        return n;
    }
};

TEST_F(Cli, RunWritesResultsAndRerunComputesNothing) {
    Output first = soma("run p.yaml --cache c");
    ASSERT_EQ(first.rc, 0) << first.err;
    expectSays(first.out, {"roundtrip: 4 computed, 0 from cache"});
    EXPECT_TRUE(fs::exists(dir / "results/roundtrip/smooth.grid.vdb"));
    EXPECT_TRUE(fs::exists(dir / "results/roundtrip/surface.mesh.ply"));
    Output second = soma("run p.yaml --cache c");
    ASSERT_EQ(second.rc, 0) << second.err;
    expectSays(second.out, {"roundtrip: 0 computed, 2 from cache"});
    // One parameter edit recomputes the node and its descendants, not the phantom.
    Output edited = soma("run p.yaml --cache c --set smooth.width=2 --json");
    ASSERT_EQ(edited.rc, 0) << edited.err;
    EXPECT_NE(edited.out.find("\"smooth\": {\n   \"seconds\""), std::string::npos);
    EXPECT_NE(edited.out.find("\"state\": \"computed\""), std::string::npos);
    expectSays(soma("graph p.yaml --cache c --set smooth.width=3").out,
               {"smooth  vdb.filter  [stale]", "sdf  vdb.mesh_to_sdf  [cached]"});
}

TEST_F(Cli, SinkWritesItsFileOnEveryRunFromCachedInputs) {
    std::ofstream(dir / "w.yaml") << "pipeline: w\nnodes:\n  s: {type: acquire.phantom, params: {detail: 2}}\n"
                                     "  w: {type: io.write_mesh, in: {mesh: s.mesh}, params: {path: out/ball.obj}}\n"
                                     "outputs: [w]\n";
    fs::create_directories(dir / "out");
    ASSERT_EQ(soma("run w.yaml --cache c").rc, 0);
    ASSERT_TRUE(fs::exists(dir / "out/ball.obj"));
    fs::remove(dir / "out/ball.obj");
    Output again = soma("run w.yaml --cache c");
    ASSERT_EQ(again.rc, 0) << again.err;
    expectSays(again.out, {"0 computed, 1 from cache"});
    expectSays(soma("inspect out/ball.obj").out, {"162 vertices, 320 triangles"});
}

TEST_F(Cli, ExplainNamesTheChangedParameter) {
    ASSERT_EQ(soma("run p.yaml --cache c").rc, 0);
    Output explain = soma("explain p.yaml sdf --cache c --set voxel=0.02");
    ASSERT_EQ(explain.rc, 0) << explain.err;
    expectSays(explain.out, {"state: stale", "parameter 'voxel' changed: \"0.01\" -> \"0.02\""});
    expectSays(soma("explain p.yaml smooth --cache c --set voxel=0.02").out,
               {"input 'grid' changed: upstream sdf.sdf is stale"});
}

TEST_F(Cli, ExitCodesSayWhatWentWrong) {
    std::ofstream(dir / "bad.yaml") << "pipeline: bad\nnodes:\n  a: {type: vdb.filtr}\noutputs: [a.grid]\n";
    Output invalid = soma("run bad.yaml --cache c");
    EXPECT_EQ(invalid.rc, 2);
    EXPECT_NE(invalid.err.find("bad.yaml:3:13: error: unknown node type 'vdb.filtr' (did you mean 'vdb.filter'?)"),
              std::string::npos)
        << invalid.err;
    EXPECT_EQ(soma("run --no-such-flag p.yaml").rc, 2);
    EXPECT_EQ(soma("run p.yaml --target nowhere.mesh --cache c").rc, 2);
    // A truncated input file fails its node: exit 1, naming the node and the file.
    std::ofstream(dir / "broken.ply") << "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
                                         "property float y\nproperty float z\nend_header\n\x01\x02";
    std::ofstream(dir / "read.yaml")
        << "pipeline: read\nnodes:\n  m: {type: io.read_mesh, params: {path: broken.ply}}\n"
           "outputs: [m.mesh]\n";
    Output failed = soma("run read.yaml --cache c");
    EXPECT_EQ(failed.rc, 1);
    expectSays(failed.err, {"node 'm' (io.read_mesh) failed", "broken.ply"});
    std::ofstream(dir / "missing.yaml")
        << "pipeline: m\nnodes:\n  m: {type: io.read_mesh, params: {path: nowhere.ply}}\n"
           "outputs: [m.mesh]\n";
    Output missing = soma("run missing.yaml --cache c");
    EXPECT_EQ(missing.rc, 2);
    expectSays(missing.err, {"missing.yaml:3:42: error: node 'm': cannot read file"});
}

// Files in a results folder's top level: name -> content.
std::map<std::string, std::string> topFiles(const fs::path& folder) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::directory_iterator(folder))
        if (e.is_regular_file()) files[e.path().filename().string()] = slurp(e.path());
    return files;
}

TEST_F(Cli, FailedRunMovesTheEarlierResultsToStaleAndRecordsItsError) {
    ASSERT_EQ(soma("run p.yaml --cache c").rc, 0);
    fs::copy_file(dir / "results/roundtrip/surface.mesh.ply", dir / "good.ply");
    std::ofstream(dir / "broken.ply") << "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
                                         "property float y\nproperty float z\nend_header\n\x01\x02";
    std::ofstream(dir / "q.yaml") << "pipeline: q\nparams: {path: good.ply}\nnodes:\n"
                                     "  m: {type: io.read_mesh, params: {path: \"${path}\"}}\n"
                                     "  sdf: {type: vdb.mesh_to_sdf, in: {mesh: m.mesh}, params: {voxel: 0.02}}\n"
                                     "outputs: [m.mesh, sdf.sdf]\n";
    ASSERT_EQ(soma("run q.yaml --cache c").rc, 0);
    const fs::path results = dir / "results/q";
    std::map<std::string, std::string> good = topFiles(results);
    ASSERT_EQ(good.size(), 3u) << "two outputs and run.json";
    nlohmann::json first = nlohmann::json::parse(good.at("run.json"));
    EXPECT_EQ(first["status"], "ok");
    EXPECT_EQ(first["overrides"].size(), 0u);
    ASSERT_EQ(first["outputs"].size(), 2u);
    for (const auto& [file, output] : first["outputs"].items()) {
        EXPECT_TRUE(good.count(file)) << file;
        EXPECT_EQ(output["key"].get<std::string>().size(), 32u) << file;
    }

    Output failed = soma("run q.yaml --cache c --set path=broken.ply");
    ASSERT_EQ(failed.rc, 1) << failed.err;
    std::map<std::string, std::string> after = topFiles(results);
    ASSERT_EQ(after.size(), 1u) << "only the failed run's record is left beside stale/";
    nlohmann::json record = nlohmann::json::parse(after.at("run.json"));
    EXPECT_EQ(record["status"], "failed");
    EXPECT_NE(record["error"].get<std::string>().find("broken.ply"), std::string::npos) << record.dump();
    EXPECT_EQ(record["overrides"][0], "path=broken.ply");
    expectSays(failed.err, {"moved to"});
    // Nothing is lost: the good run's files and record, byte for byte, in stale/<its id>/.
    const fs::path stale = results / "stale" / first["id"].get<std::string>();
    EXPECT_EQ(topFiles(stale), good);

    Output inspect = soma("inspect '" + (stale / "m.mesh.ply").string() + "'");
    EXPECT_EQ(inspect.rc, 0) << inspect.err;
    EXPECT_NE(inspect.out.find("made by run " + first["id"].get<std::string>()), std::string::npos) << inspect.out;
    expectSays(inspect.out, {"stale:"});
    Output explain = soma("explain q.yaml m --cache c");
    expectSays(explain.out, {"failed"});

    // A good run again: its own files, the failed run's record in stale/ too (nothing else was its).
    ASSERT_EQ(soma("run q.yaml --cache c").rc, 0);
    EXPECT_EQ(topFiles(results).size(), 3u);
    EXPECT_TRUE(fs::exists(results / "stale" / record["id"].get<std::string>() / "run.json"));
    expectSays(soma("explain q.yaml m --cache c").out, {"m.mesh.ply: run ", "this key"});
    expectSays(soma("explain q.yaml sdf --cache c --set sdf.voxel=0.03").out, {"another key"});
}

TEST_F(Cli, VersionAndAnUnknownCommandAreAnswered) {
    Output version = soma("--version");
    EXPECT_EQ(version.rc, 0);
    EXPECT_EQ(version.out.rfind("soma ", 0), 0u) << version.out;
    for (const char* part : {"\ncommit ", "\nbuild ", "OpenVDB 1", "CGAL 5", "oneTBB 20", "Eigen 3"})
        EXPECT_NE(version.out.find(part), std::string::npos) << part << " in " << version.out;
    Output typo = soma("runn p.yaml");
    EXPECT_EQ(typo.rc, 2);
    expectSays(typo.err, {"unknown command 'runn' (did you mean 'run'?)", "inspect"});
}

TEST_F(Cli, TwoProcessesOnOneCacheBothSucceedWithIdenticalResults) {
    pid_t a = spawn({"run", "p.yaml", "--cache", "shared", "--results", "ra", "--quiet"});
    pid_t b = spawn({"run", "p.yaml", "--cache", "shared", "--results", "rb", "--quiet"});
    EXPECT_EQ(wait(a), 0);
    EXPECT_EQ(wait(b), 0);
    std::string x = slurp(dir / "ra/roundtrip/surface.mesh.ply"), y = slurp(dir / "rb/roundtrip/surface.mesh.ply");
    EXPECT_FALSE(x.empty());
    EXPECT_TRUE(x == y) << "the meshes differ between the two runs";
    // .vdb files carry a random UUID, so compare the grids' content instead of the bytes.
    auto gridHash = [&](const char* results) {
        return nodes::GridValue(vdb::readGrids(dir / results / "roundtrip/smooth.grid.vdb").at(0)).contentHash();
    };
    EXPECT_EQ(gridHash("ra"), gridHash("rb"));
    EXPECT_EQ(entries(dir / "shared"), 4u); // one entry per output port, none duplicated or torn
    expectSays(soma("run p.yaml --cache shared").out, {"0 computed"});
}

TEST_F(Cli, KillDuringACacheWriteLeavesNothingTrusted) {
    pid_t victim = spawn({"run", "p.yaml", "--cache", "k", "--jobs", "1"}, {"SOMA_TEST_CACHE_WRITE_DELAY_MS=5000"});
    // Wait until the first entry's payload is written and the writer sleeps before publishing.
    bool writing = false;
    for (int i = 0; i < 600 && !writing; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        std::error_code ec;
        for (auto& t : fs::directory_iterator(dir / "k" / "tmp", ec))
            writing |= t.path().extension() == ".tmp" && fs::exists(t.path() / "value.ply");
    }
    ASSERT_TRUE(writing) << "never saw a cache write in progress";
    kill(victim, SIGKILL);
    EXPECT_EQ(wait(victim), 128 + SIGKILL);
    EXPECT_EQ(entries(dir / "k"), 0u); // the half-written entry never became visible
    Output rerun = soma("run p.yaml --cache k");
    ASSERT_EQ(rerun.rc, 0) << rerun.err;
    expectSays(rerun.out, {"4 computed"});
    EXPECT_EQ(rerun.err.find("warning"), std::string::npos) << rerun.err;
    Output reference = soma("run p.yaml --cache fresh --results ref");
    EXPECT_EQ(slurp(dir / "results/roundtrip/surface.mesh.ply"), slurp(dir / "ref/roundtrip/surface.mesh.ply"));
    // gc removes the dead writer's temporary folder.
    expectSays(soma("cache gc --cache k").out, {"1 abandoned writes"});
}

TEST_F(Cli, InspectAndVdbPrintReadTheCachedGrid) {
    ASSERT_EQ(soma("run p.yaml --cache c").rc, 0);
    Output inspect = soma("inspect results/roundtrip/smooth.grid.vdb");
    ASSERT_EQ(inspect.rc, 0) << inspect.err;
    expectSays(inspect.out, {"class level set", "voxel 0.01 x 0.01 x 0.01 m", "soma_node = smooth"});
    expectSays(soma("inspect results/roundtrip/surface.mesh.ply").out, {"1 component, 0 boundary loops", "genus 0"});
    if (!fs::exists("/usr/bin/vdb_print")) GTEST_SKIP() << "vdb_print not installed (Debian libopenvdb-tools)";
    std::size_t printed = 0;
    for (auto& e : fs::recursive_directory_iterator(dir / "c" / "objects"))
        if (e.path().extension() == ".vdb") {
            std::string cmd = "/usr/bin/vdb_print '" + e.path().string() + "' >/dev/null 2>&1";
            EXPECT_EQ(std::system(cmd.c_str()), 0) << e.path();
            ++printed;
        }
    EXPECT_EQ(printed, 2u);
}

// Each mistake on the command line gets exit code 2 and a message naming what was wrong (and,
// for a near miss, the word that was meant).
TEST_F(Cli, EveryCommandLineMistakeIsNamed) {
    const std::vector<std::pair<std::string, std::string>> mistakes = {
        {"runn p.yaml", "unknown command 'runn' (did you mean 'run'?)"},
        {"run p.yaml --jbos 2", "soma run: unknown option '--jbos' (did you mean '--jobs'?)"},
        {"run", "soma run: pipeline is required"},
        {"run nowhere.yaml", "nowhere.yaml:1:1: error: cannot open pipeline file"},
        {"run p.yaml --set voxel", "--set expects key=value (name, node.param or node.type), got 'voxel'"},
        {"run p.yaml --set shap.radius=1", "no node 'shap' (did you mean 'shape'?)"},
        {"run p.yaml --set shape.radus=0.1", "unknown parameter 'radus' for acquire.phantom (did you mean 'radius'?)"},
        {"run p.yaml --set shape.radius=-5", "= -5 is out of range [0.001, 10] (m)"},
        {"run p.yaml --jobs 0", "soma run: --jobs: Value 0 not in range 1 to 1024"},
        {"run p.yaml --memory lots", "soma run: Could not convert: --memory = lots"},
        {"run p.yaml --target shap.mesh", "--target shap.mesh: error: no node 'shap' (did you mean 'shape'?)"},
        {"run p.yaml extra.yaml", "soma run: unexpected argument 'extra.yaml'"},
        {"--verbose run p.yaml", "soma: unknown option '--verbose': options follow the command"},
        {"nodes vdb.filtr", "unknown node type 'vdb.filtr' (did you mean 'vdb.filter'?)"},
        {"inspect p.yaml", "p.yaml: cannot inspect '.yaml' files; known: .csv"},
        {"inspect nowhere.ply", "nowhere.ply: no such file"},
        {"inspect x.ply --up w", "soma inspect: --up: w not in {x,y,z,-x,-y,-z,auto}"},
        {"cache prune", "soma cache: action: prune not in {ls,du,gc,clear}"},
        {"help vdb.filtr", "no help on 'vdb.filtr' (did you mean 'vdb.filter'?)"},
    };
    for (const auto& [args, expected] : mistakes) {
        Output r = soma(args);
        EXPECT_EQ(r.rc, 2) << args << ": " << r.err;
        EXPECT_NE(r.err.find(expected), std::string::npos) << "soma " << args << " said:\n" << r.err;
    }
}

// `soma inspect` reads a mesh as the file route does: a frustum 170 cm tall with y up (feet
// wider than the head) is shown in metres and z up, with the guesses and their reasons; given
// units and axis are used as declared.
TEST_F(Cli, InspectGuessesAMeshsUnitsAndUpAxis) {
    std::ofstream obj(dir / "frustum.obj");
    obj << "v -20 0 -15\nv 20 0 -15\nv 20 0 15\nv -20 0 15\nv -10 170 -7.5\nv 10 170 -7.5\nv 10 170 7.5\nv -10 170 "
           "7.5\n"
           "f 1 2 3\nf 1 3 4\nf 5 7 6\nf 5 8 7\nf 1 6 2\nf 1 5 6\nf 2 7 3\nf 2 6 7\nf 3 8 4\nf 3 7 8\nf 4 5 1\nf 4 8 "
           "5\n";
    obj.close();
    Output guessed = soma("inspect frustum.obj");
    ASSERT_EQ(guessed.rc, 0) << guessed.err;
    expectSays(guessed.out, {"read as units cm (guessed", "up y (guessed", " x 1.7000 m)"});
    Output declared = soma("inspect frustum.obj --units mm --up z");
    ASSERT_EQ(declared.rc, 0) << declared.err;
    expectSays(declared.out, {"read as units mm (declared), up z (declared)", "(size 0.0400 x 0.1700 x 0.0300 m)"});
    std::ofstream(dir / "t.csv") << "a,b\n1,2\n";
    Output table = soma("inspect t.csv --units cm");
    EXPECT_EQ(table.rc, 2);
    expectSays(table.err, {"t.csv: --units and --up are for meshes, not .csv files"});
}

// The hole sizes: a 100 mm square sheet of 10 mm cells with a 40 mm square hole, in mm: the
// outline is 400 mm around and 141 mm across its diagonal, the hole 160 mm and 57 mm.
TEST_F(Cli, InspectReportsEachHolesPerimeterAndSpan) {
    std::ofstream obj(dir / "sheet.obj");
    for (int j = 0; j <= 10; ++j)
        for (int i = 0; i <= 10; ++i) obj << "v " << 10 * i << " " << 10 * j << " 0\n";
    for (int j = 0; j < 10; ++j)
        for (int i = 0; i < 10; ++i) {
            if (i >= 3 && i <= 6 && j >= 3 && j <= 6) continue;
            const int a = j * 11 + i + 1; // OBJ counts from 1
            obj << "f " << a << " " << a + 1 << " " << a + 12 << "\nf " << a << " " << a + 12 << " " << a + 11 << "\n";
        }
    obj.close();
    Output inspect = soma("inspect sheet.obj --units mm --up z");
    ASSERT_EQ(inspect.rc, 0) << inspect.err;
    expectSays(inspect.out, {"2 boundary loops"});
    EXPECT_NE(inspect.out.find("boundary loops, longest first (perimeter/span across, m): 0.400/0.141, 0.160/0.057\n"),
              std::string::npos)
        << inspect.out;
}

// Help, the man page and completion are generated from the declarations `--help` prints.
TEST_F(Cli, HelpManPageAndCompletionComeFromTheDeclarations) {
    EXPECT_NE(soma("help run").out.find("--jobs"), std::string::npos);
    EXPECT_NE(soma("help remesh.poisson").out.find("param voxel"), std::string::npos);
    EXPECT_NE(soma("help").out.find("export-scan"), std::string::npos);
    Output man = soma("help --man");
    ASSERT_EQ(man.rc, 0) << man.err;
    EXPECT_EQ(man.out.rfind(".TH SOMA 1", 0), 0u);
    for (const char* part : {".SS run", ".B \\-\\-jobs", ".SS remesh.poisson (version", ".SS export\\-scan"})
        EXPECT_NE(man.out.find(part), std::string::npos) << part;
    if (std::system("command -v man >/dev/null 2>&1") == 0) {
        std::ofstream(dir / "soma.1") << man.out;
        std::string cmd = "cd '" + dir.string() + "' && MANWIDTH=100 man -l soma.1 > man.txt 2>&1";
        EXPECT_EQ(std::system(cmd.c_str()), 0);
        EXPECT_NE(slurp(dir / "man.txt").find("remesh.poisson (version"), std::string::npos);
    }
    EXPECT_EQ(soma("complete -- run p.yaml --set shape.ra").out, "shape.radius=\n");
    EXPECT_EQ(soma("complete -- run p.yaml --set shape.shape=cy").out, "shape.shape=cylinder\n");
    EXPECT_EQ(soma("complete -- inspect x.ply --units c").out, "cm\n");
    // The bash script as bash runs it: the key after --set, without the part bash keeps (after '=').
    std::ofstream(dir / "complete.sh")
        << "source <(soma completion bash)\n"
           "COMP_LINE='soma run p.yaml --set shape.shape=sp'; COMP_POINT=${#COMP_LINE}\n"
           "_soma; echo \"${COMPREPLY[*]}\"\n"
           "COMP_LINE='soma ru'; COMP_POINT=${#COMP_LINE}; _soma; echo \"${COMPREPLY[*]}\"\n";
    const std::string bin = fs::path(SOMA_BINARY).parent_path().string();
    std::string cmd = "cd '" + dir.string() + "' && PATH='" + bin + "':$PATH bash complete.sh > completed.txt 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    EXPECT_EQ(slurp(dir / "completed.txt"), "sphere\nrun\n");
}

TEST_F(Cli, NodesListsEveryTypeWithParameters) {
    Output nodes = soma("nodes vdb.mesh_to_sdf");
    ASSERT_EQ(nodes.rc, 0);
    EXPECT_NE(nodes.out.find("param voxel = 0.005 m  [float in [0.0001, 1]]  voxel edge length"), std::string::npos)
        << nodes.out;
    EXPECT_EQ(soma("nodes vdb.mesh_to_sfd").rc, 2);
    Output markdown = soma("nodes --markdown");
    EXPECT_NE(markdown.out.find("### `vdb.filter` (version 1)"), std::string::npos);
}

// docs/nodes.md is the reference a reader opens: it must be what `soma nodes --markdown` prints
// (regenerate it with that command when a node changes).
TEST_F(Cli, TheCommittedNodeReferenceIsWhatSomaNodesPrints) {
    const fs::path committed = fs::path(SOMA_SOURCE_DIR) / "docs/nodes.md";
    ASSERT_TRUE(fs::exists(committed)) << committed;
    Output markdown = soma("nodes --markdown");
    ASSERT_EQ(markdown.rc, 0);
    EXPECT_TRUE(markdown.out == slurp(committed))
        << "docs/nodes.md is stale: run soma nodes --markdown > docs/nodes.md";
}

} // namespace
} // namespace soma::test
