// acquire.file, acquire.virtual and the `soma scan` command.
#include "nodes/register.h"
#include "nodes/io/mesh_file_params.h"
#include "nodes/values/landmarks_value.h"
#include "nodes/values/mesh_value.h"
#include "nodes/values/table_value.h"

#include "hw/device.h"
#include "hw/scanner/scan_export.h"
#include "io/body_frame.h"
#include "io/mesh_io.h"
#include "hw/subjects/ansur.h"
#include "hw/subjects/body.h"
#include "hw/subjects/mesh_subjects.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>

namespace soma::nodes {

namespace {

/// Everything acquire.virtual and `soma scan` need, with the node's defaults.
struct VirtualScanRequest {
    std::string subject = "builtin", preset = "female-average", pose = "standard", smplBody = "woman", dataDir;
    std::map<std::string, double> overrides; ///< "stature", "chest_girth", ... (m); "adiposity"
    double voxel = 0.004;
    hw::MakeHumanBuild makehuman;
    hw::ScannerParameters scanner;
    std::uint64_t seed = 7;
};

hw::BodyParameters bodyFor(const VirtualScanRequest& r) {
    hw::BodyParameters p = r.preset == "ansur-female" ? hw::drawAnsurBody(hw::Sex::Female, r.seed)
                           : r.preset == "ansur-male" ? hw::drawAnsurBody(hw::Sex::Male, r.seed)
                                                      : hw::bodyPreset(r.preset);
    std::map<std::string, double*> fields = {{"stature", &p.stature},
                                             {"chest_girth", &p.chestGirth},
                                             {"waist_girth", &p.waistGirth},
                                             {"hip_girth", &p.hipGirth},
                                             {"adiposity", &p.adiposity}};
    for (const auto& [name, value] : r.overrides)
        if (value > 0 && fields.count(name)) *fields[name] = value;
    return p;
}

std::string sharedData(const VirtualScanRequest& r) {
    std::string dir = r.dataDir.empty() ? hw::findSharedData() : r.dataDir;
    if (dir.empty() || !std::filesystem::is_directory(dir))
        throw NodeError("subject '" + r.subject +
                        "' needs the shared data folder (../shared/data or $SOMA_SHARED_DATA); none found");
    return dir;
}

hw::Subject subjectFor(const VirtualScanRequest& r) {
    if (r.subject == "makehuman") return hw::makeHumanSubject(sharedData(r), r.makehuman, r.pose);
    if (r.pose == "rest") throw NodeError("pose 'rest' is MakeHuman's own A pose: only for subject makehuman");
    if (r.subject == "smpl") return hw::smplSubject(sharedData(r) + "/smpl/human_" + r.smplBody + ".obj");
    return hw::makeBodySubject(bodyFor(r), hw::posePreset(r.pose), {r.voxel, 3});
}

std::vector<NamedPoint> truthLandmarks(const hw::Subject& s) {
    std::vector<NamedPoint> points;
    for (const hw::Landmark& l : s.landmarks)
        points.push_back({l.name, {l.position[0], l.position[1], l.position[2]}, LandmarkSource::Truth});
    return points;
}

VirtualScanRequest requestFrom(const graph::Params& p) {
    VirtualScanRequest r;
    r.subject = p.text("subject"), r.preset = p.text("preset"), r.pose = p.text("pose");
    r.smplBody = p.text("smpl_body"), r.dataDir = p.text("data_dir");
    for (const char* name : {"stature", "chest_girth", "waist_girth", "hip_girth", "adiposity"})
        r.overrides[name] = p.number(name);
    r.voxel = p.number("voxel");
    r.makehuman = {p.number("mh_gender"), p.number("mh_muscle"), p.number("mh_weight")};
    hw::ScannerParameters& s = r.scanner;
    s.columns = static_cast<int>(p.integer("columns"));
    s.headHeights = p.integer("heads_per_column") == 1   ? std::vector<double>{0.95}
                    : p.integer("heads_per_column") == 2 ? std::vector<double>{0.55, 1.40}
                                                         : std::vector<double>{0.40, 0.95, 1.50};
    s.imageHeight = static_cast<int>(p.integer("resolution"));
    s.imageWidth = std::max(2, static_cast<int>(std::lround(0.54 * s.imageHeight)));
    s.noiseMin = p.number("noise_min_mm") * 1e-3, s.noiseMax = p.number("noise_max_mm") * 1e-3;
    s.outlierFraction = p.number("outliers");
    s.registrationTranslation = p.number("registration_mm") * 1e-3;
    s.registrationRotationDeg = p.number("registration_deg");
    s.badTriangleFraction = p.number("bad_triangles");
    s.nonManifoldFraction = p.number("non_manifold");
    s.duplicateVertexFraction = p.number("duplicate_vertices");
    s.floor = p.boolean("floor");
    if (!p.boolean("markers")) s.markerGray = s.skinGray;
    if (s.noiseMax < s.noiseMin) throw NodeError("noise_max_mm must be at least noise_min_mm");
    r.seed = static_cast<std::uint64_t>(p.integer("seed"));
    return r;
}

void declareVirtual(NodeBuilder& b) {
    b.doc("Scans a virtual subject with the virtual multi-head structured-light scanner; outputs the scan and the "
          "ground truth.")
        .version(8) // 8: the iliospinalia of a trunk narrower than the survey's pelvis; history: docs/CHANGES.md
        .compute([](ComputeContext& ctx) {
            VirtualScanRequest r = requestFrom(ctx.params());
            ctx.progress(0.05, "subject");
            hw::Subject subject = subjectFor(r);
            ctx.progress(0.4, "scanning");
            hw::Scan scan = hw::scanSubject(subject, r.scanner, r.seed);
            if (scan.mesh.vertexCount() == 0)
                throw NodeError("the scanner saw nothing: check the head layout and resolution");
            ctx.setOutput("mesh", std::make_shared<MeshValue>(std::move(scan.mesh)));
            ctx.setOutput("landmarks", std::make_shared<LandmarksValue>(truthLandmarks(subject)));
            ctx.setOutput("truth", std::make_shared<MeshValue>(std::move(subject.mesh)));
        });
    b.output("mesh", "Mesh")
        .doc("the scan: range-image patches with gray, per-head labels, noise_sd/outlier/floor scalars; m, z up");
    b.output("truth", "Mesh").doc("the watertight source surface with body-part labels (1 head .. 6 right leg)");
    b.output("landmarks", "Landmarks").doc("the subject's landmarks on the source surface (source: truth)");
    b.choice("subject", "builtin", {"builtin", "makehuman", "smpl"})
        .doc("built-in parametric body, or a mesh from the shared data");
    std::vector<std::string> presets = hw::bodyPresetNames();
    presets.push_back("ansur-female"), presets.push_back("ansur-male");
    b.choice("preset", "female-average", presets)
        .doc("built-in body; ansur-* draws one from ANSUR II statistics with the seed");
    std::vector<std::string> poses = hw::poseNames();
    poses.push_back("rest");
    b.choice("pose", "standard", poses)
        .doc("posture; makehuman is posed by linear blend skinning with its default rig, 'rest' (makehuman only) keeps "
             "its A pose");
    b.number("stature", 0).range(0, 2.4).unit("m").doc("override the preset (0 keeps it)");
    b.number("chest_girth", 0).range(0, 2).unit("m").doc("override the preset (0 keeps it)");
    b.number("waist_girth", 0).range(0, 2).unit("m").doc("override the preset (0 keeps it)");
    b.number("hip_girth", 0).range(0, 2).unit("m").doc("override the preset (0 keeps it)");
    b.number("adiposity", 0).range(0, 1).doc("override the preset: 0 thin .. 1 obese (0 keeps it)");
    b.number("voxel", 0.004).range(0.001, 0.02).unit("m").doc("built-in body: level-set voxel of the source surface");
    b.number("mh_gender", 0).range(0, 1).doc("makehuman: 0 female .. 1 male");
    b.number("mh_muscle", 0.5).range(0, 1).doc("makehuman: muscle, 0.5 average");
    b.number("mh_weight", 0.5).range(0, 1).doc("makehuman: weight, 0.5 average, 1 obese");
    b.choice("smpl_body", "woman", {"woman", "man"}).doc("smpl: which body");
    b.text("data_dir", "").doc("shared data folder for makehuman/smpl (empty: $SOMA_SHARED_DATA or ../shared/data)");
    b.integer("columns", 4).range(1, 16).doc("scanner columns around the subject");
    b.integer("heads_per_column", 2).range(1, 3).doc("camera/projector heads on each column");
    b.integer("resolution", 520).range(16, 4096).unit("pixels").doc("range-image rows per head (columns: 0.54 x rows)");
    b.number("noise_min_mm", 0.2).range(0, 10).unit("mm").doc("depth noise SD facing the head");
    b.number("noise_max_mm", 1.4).range(0, 20).unit("mm").doc("depth noise SD at grazing incidence");
    b.number("outliers", 4e-4).range(0, 0.1).doc("fraction of points thrown along their ray by 2-15 cm");
    b.number("registration_mm", 0.25).range(0, 20).unit("mm").doc("SD of each head's registration offset");
    b.number("registration_deg", 0.02).range(0, 5).unit("deg").doc("SD of each head's registration rotation");
    b.number("bad_triangles", 3e-4)
        .range(0, 0.1)
        .doc("merge defects: slivers, zero-area and repeated-index border triangles, per triangle");
    b.number("non_manifold", 2e-4)
        .range(0, 0.1)
        .doc("merge defects: third triangles on edges where patches overlap, per triangle");
    b.number("duplicate_vertices", 2e-4)
        .range(0, 0.1)
        .doc("merge defects: vertices doubled in place (unwelded seams), per triangle");
    b.boolean("floor", true).doc("scan the floor around the feet");
    b.boolean("markers", true).doc("dark 1 cm skin markers at the landmarks");
    b.integer("seed", 7).range(0, 1e15).doc("noise, outliers and registration errors follow from it");
}

/// One row: the frame the file was read in, declared or guessed, and the height it gives.
Table frameTable(const std::string& path, const io::FileFrame& frame, const io::Mesh& scan) {
    float lo = INFINITY, hi = -INFINITY;
    for (const io::Vec3f& p : scan.positions) lo = std::min(lo, p[2]), hi = std::max(hi, p[2]);
    Table table;
    table.addText("file", {std::filesystem::path(path).filename().string()});
    table.addText("units", {io::lengthUnitName(frame.units)}).addText("up", {io::upAxisName(frame.up)});
    table.addNumbers("height", "m", {double(hi) - double(lo)});
    table.addText("units_reason", {frame.unitsReason}).addText("up_reason", {frame.upReason});
    return table;
}

void declareFile(NodeBuilder& b) {
    b.doc("Reads a scanner's export (PLY, OBJ, OFF, STL, XYZ) as a scan: units and up axis declared or guessed from "
          "the body.")
        .version(4) // 4: the frame's first column is the subject id; history: docs/CHANGES.md
        .compute(
            [](ComputeContext& ctx) {
        const io::ReadOptions options = meshReadOptions(ctx.params());
        const std::string path = ctx.path("path").string();
        io::FileFrame frame;
        ctx.progress(0.0, "reading");
        io::Mesh scan = io::readMesh(path, options, &frame);
        ctx.progress(0.8, "checking the frame");
        io::checkBodyExtent(scan, frame.units, path);
        if (!frame.confident) ctx.warn(path + ": up axis " + frame.upReason);
        if (options.up != io::UpAxis::Auto) { // a declared axis the shape disagrees with is worth a word
            std::string reason;
            bool sure = false;
            const io::UpAxis shape = io::guessUpAxis(scan, &reason, &sure);
            if (sure && shape != io::UpAxis::Z)
                ctx.warn(fmt::format("{}: declared up {}, but read so the body's shape points up along {} ({}): is the "
                                     "declared axis wrong, or the body not standing?",
                                     path, io::upAxisName(options.up), io::upAxisName(shape), reason));
        }
        ctx.setOutput("frame", std::make_shared<TableValue>(
                                   withSubject(ctx.params().text("subject"), frameTable(path, frame, scan))));
        ctx.setOutput("mesh", std::make_shared<MeshValue>(std::move(scan)));
        });
    b.output("mesh", "Mesh").doc("the scan, metres, z up");
    b.output("frame", "Table")
        .doc("one row: file (name), units, up (as used), height [m], units_reason, up_reason ('declared' or how it was "
             "guessed)")
        .summary({"file", "units", "up", "height"});
    declareMeshFileParams(
        b, FrameDefault::Guessed,
        {"scan file; its content enters the cache key",
         "length unit of the file; auto: the one that makes the body's height a stature",
         "the file's up axis; auto: the axis the surface spreads most along, signed by where its centre lies",
         "OBJ only: comma-separated groups to keep (e.g. body)"});
    declareSubject(b);
}

/// A command's words read in order: `at` is the option at hand, `value()` takes the word after it.
struct CommandArgs {
    const std::vector<std::string>& args;
    std::size_t at = 0;
    /// \throw std::invalid_argument when the option is the last word
    std::string value() {
        if (at + 1 >= args.size()) throw std::invalid_argument(args[at] + " needs a value");
        return args[++at];
    }
};

// soma scan [--preset P] [--pose Q] [--seed N] [--subject S] [--voxel V] [--resolution R] --out DIR
int scanCommand(const std::vector<std::string>& args) {
    VirtualScanRequest r;
    std::string out;
    r.scanner.imageWidth = 280;
    for (CommandArgs c{args}; c.at < args.size(); ++c.at) {
        const std::string& a = args[c.at];
        if (a == "--preset")
            r.preset = c.value();
        else if (a == "--pose")
            r.pose = c.value();
        else if (a == "--seed")
            r.seed = std::stoull(c.value());
        else if (a == "--subject")
            r.subject = c.value();
        else if (a == "--voxel")
            r.voxel = std::stod(c.value());
        else if (a == "--resolution")
            r.scanner.imageHeight = std::stoi(c.value()), r.scanner.imageWidth = int(0.54 * r.scanner.imageHeight);
        else if (a == "--out")
            out = c.value();
        else if (a == "-h" || a == "--help") {
            std::cout << "soma scan [--subject builtin|makehuman|smpl] [--preset NAME] [--pose NAME|rest] [--seed N]\n"
                         "          [--voxel M] [--resolution ROWS] --out DIR\n"
                         "writes DIR/scan.ply, DIR/truth.ply, DIR/landmarks.csv|json, DIR/truth.json\n";
            return 0;
        } else
            throw std::invalid_argument("unknown option '" + a + "' (try soma scan --help)");
    }
    if (out.empty()) throw std::invalid_argument("soma scan needs --out DIR");
    hw::Subject subject = subjectFor(r);
    hw::Scan scan = hw::scanSubject(subject, r.scanner, r.seed);
    std::filesystem::create_directories(out);
    io::writeMesh(out + "/scan.ply", scan.mesh);
    io::writeMesh(out + "/truth.ply", subject.mesh);
    std::vector<NamedPoint> points = truthLandmarks(subject);
    writeLandmarksCsv(out + "/landmarks.csv", points);
    std::ofstream(out + "/landmarks.json") << landmarksJson(points);
    nlohmann::json truth = {{"subject", subject.name},
                            {"units", "m"},
                            {"measurements", subject.measurements},
                            {"scan_points", scan.mesh.vertexCount()},
                            {"outliers", scan.outliers},
                            {"seed", r.seed}};
    std::ofstream(out + "/truth.json") << truth.dump(2) << "\n";
    std::cout << fmt::format("{}: {} scan points, {} triangles; truth {} vertices -> {}/\n", subject.name,
                             scan.mesh.vertexCount(), scan.mesh.triangleCount(), subject.mesh.vertexCount(), out);
    return 0;
}

// soma export-scan IN OUT [--in-units U] [--in-up A] [--vertices N] [--holes N] [--hole-min M] [--hole-max M]
// [--patches N]
//                  [--flip SHARE] [--seam-gaps] [--normals] [--keep-heights FROM TO] [--up A] [--units U] [--seed N]
int exportScanCommand(const std::vector<std::string>& args) {
    std::vector<std::string> files;
    io::ReadOptions in;
    hw::ExportDefects d;
    io::UpAxis up = io::UpAxis::Z;
    io::LengthUnit units = io::LengthUnit::Metre;
    std::uint64_t seed = 1;
    for (CommandArgs c{args}; c.at < args.size(); ++c.at) {
        const std::string& a = args[c.at];
        if (a == "--in-units")
            in.units = io::parseLengthUnit(c.value());
        else if (a == "--in-up")
            in.up = io::parseUpAxis(c.value());
        else if (a == "--vertices")
            d.vertices = std::stoull(c.value());
        else if (a == "--holes")
            d.holes = std::stoi(c.value());
        else if (a == "--hole-min")
            d.holeRadiusMin = std::stod(c.value()) / 2;
        else if (a == "--hole-max")
            d.holeRadiusMax = std::stod(c.value()) / 2;
        else if (a == "--patches")
            d.patches = std::stoi(c.value());
        else if (a == "--flip")
            d.flippedShare = std::stod(c.value());
        else if (a == "--seam-gaps")
            d.seamGaps = true;
        else if (a == "--normals")
            d.keepNormals = true;
        else if (a == "--keep-heights")
            d.keepFrom = std::stod(c.value()), d.keepTo = std::stod(c.value());
        else if (a == "--up")
            up = io::parseUpAxis(c.value());
        else if (a == "--units")
            units = io::parseLengthUnit(c.value());
        else if (a == "--seed")
            seed = std::stoull(c.value());
        else if (a == "-h" || a == "--help") {
            std::cout
                << "soma export-scan IN OUT [--in-units U] [--in-up A] [--vertices N] [--holes N] [--hole-min M]\n"
                   "          [--hole-max M] [--patches N] [--flip SHARE] [--seam-gaps] [--normals] [--keep-heights "
                   "FROM TO]\n"
                   "          [--up A] [--units U] [--seed N]\n"
                   "writes OUT: the closed mesh IN as scanner software exports it: decimated to N vertices (quadric\n"
                   "collapses; all by default), N holes (diameters from --hole-min to\n"
                   "--hole-max m, log-uniform), unwelded patches (with gaps along their seams), a share of them wound\n"
                   "inward, no normals unless --normals, only the band FROM-TO of the height (fractions),\n"
                   "in units U with up axis A (metres and z by default)\n";
            return 0;
        } else if (!a.empty() && a[0] == '-')
            throw std::invalid_argument("unknown option '" + a + "' (try soma export-scan --help)");
        else
            files.push_back(a);
    }
    if (files.size() != 2)
        throw std::invalid_argument("soma export-scan needs IN and OUT (try soma export-scan --help)");
    if (up == io::UpAxis::Auto || units == io::LengthUnit::Auto)
        throw std::invalid_argument("--up and --units name the file's frame: not auto");
    hw::ExportedScan e = hw::exportScan(io::readMesh(files[0], in), d, seed);
    io::writeMesh(files[1], hw::toFileFrame(e.mesh, up, units));
    std::cout << fmt::format(
        "{}: {} vertices, {} triangles; largest hole {:.0f} mm across, {} patches inward; {} up, {}\n", files[1],
        e.mesh.vertexCount(), e.mesh.triangleCount(), 2e3 * e.largestHoleRadius, e.flippedPatches, io::upAxisName(up),
        io::lengthUnitName(units));
    return 0;
}

/// A command that answers bad usage with exit 2 and a failure with exit 1, both on stderr.
graph::Command guardedCommand(const char* name, const char* doc, int (*run)(const std::vector<std::string>&)) {
    return {doc, [name, run](const std::vector<std::string>& args) {
                try {
                    return run(args);
                } catch (const std::invalid_argument& e) {
                    std::cerr << "soma " << name << ": " << e.what() << "\n";
                    return 2;
                } catch (const std::exception& e) {
                    std::cerr << "soma " << name << ": " << e.what() << "\n";
                    return 1;
                }
            }};
}

} // namespace

void registerAcquireScanNodes(graph::Registries& r) {
    addFamily(r.nodes, "acquire", {{"virtual", declareVirtual}, {"file", declareFile}});
    r.commands["scan"] = guardedCommand("scan", "write a virtual scan and its ground truth to files", scanCommand);
    r.commands["export-scan"] = guardedCommand(
        "export-scan", "write a closed mesh as scanner software exports it (holes, patches, inward winding, a frame)",
        exportScanCommand);
}

} // namespace soma::nodes
