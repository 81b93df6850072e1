// soma cohort: the subjects' processes, their status files and the Snakefile.
#include "nodes/cohort/cohort_run.h"

#include "graph/atomic_file.h"
#include "graph/cache.h"
#include "graph/pipeline.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

extern char** environ;

namespace soma::nodes::cohort {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

/// Absolute: the subjects' processes, Snakemake's jobs among them, run in other folders.
fs::path cacheDir(const CohortOptions& o) { return fs::absolute(o.cache.empty() ? graph::defaultCacheDir() : o.cache); }

fs::path somaProgram(const CohortOptions& o) {
    if (!o.soma.empty()) return fs::absolute(o.soma);
    std::error_code ec;
    fs::path self = fs::read_symlink("/proc/self/exe", ec); // Linux: the running program
    if (ec) throw CohortError("cannot find the soma program (/proc/self/exe): give --soma PATH");
    return self;
}

fs::path subjectDir(const fs::path& out, const std::string& subject) { return out / "subjects" / subject; }

std::string fixed(double v) { return fmt::format("{}", v); }

/// The last "error: ..." line a soma run printed, or the log's last line.
std::string errorOf(const fs::path& log) {
    std::ifstream in(log);
    std::string line, last, error;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        last = line;
        if (line.rfind("error: ", 0) == 0) error = line.substr(7);
    }
    return error.empty() ? last : error;
}

/// A process running one subject's soma run.
struct Running {
    std::size_t row;
    pid_t pid;
    Clock::time_point start;
};

pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = 0;
    int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw CohortError(fmt::format("cannot start {}: {}", argv[0], std::strerror(rc)));
    return pid;
}

/// What the finished run says of itself: its run.json's status and error, else the exit status.
SubjectStatus finish(const ManifestRow& row, const fs::path& results, int waitStatus, double seconds,
                     const fs::path& log) {
    SubjectStatus s{row.subject, "failed", "", seconds, results};
    std::ifstream in(results / "run.json");
    json record = json::parse(in, nullptr, false);
    if (WIFEXITED(waitStatus) && WEXITSTATUS(waitStatus) == 0 && record.is_object() &&
        record.value("status", "") == "ok")
        s.status = "ok";
    else if (WIFSIGNALED(waitStatus))
        s.error = fmt::format("killed by signal {} ({})", WTERMSIG(waitStatus), strsignal(WTERMSIG(waitStatus)));
    else
        s.error = record.is_object() && record.contains("error") ? record["error"].get<std::string>() : errorOf(log);
    return s;
}

void writeSubjectStatus(const fs::path& out, const SubjectStatus& s, const std::vector<std::string>& command) {
    json j = {{"subject", s.subject},
              {"status", s.status},
              {"error", s.error},
              {"seconds", s.seconds},
              {"results", fs::relative(s.results, fs::absolute(out)).generic_string()},
              {"command", command}};
    graph::writeFileAtomically(subjectDir(out, s.subject) / "subject.json", j.dump(1) + "\n");
}

std::string progressLine(std::size_t done, std::size_t total, double elapsed, const SubjectStatus& s) {
    const int width = 20, filled = int(width * done / std::max<std::size_t>(total, 1));
    const double left = elapsed / double(done) * double(total - done); // the subjects so far, once more each
    return fmt::format("[{}{}] {}/{}, about {:.0f} s left: {} {} ({:.1f} s)\n", std::string(filled, '#'),
                       std::string(width - filled, '.'), done, total, left, s.subject,
                       s.status == "ok" ? "ok" : "FAILED: " + s.error, s.seconds);
}

std::string shellQuoted(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

/// The options every subject's and the merge's cohort command carries over.
std::string commonArguments(const CohortOptions& o) {
    std::string a = " --out " + shellQuoted(fs::absolute(o.out).string()) + " --pipeline " +
                    shellQuoted(fs::absolute(pipelineFile(o)).string());
    for (const std::string& kv : o.sets) a += " --set " + shellQuoted(kv);
    return a;
}

/// The `soma run` command line of one subject (runSubjects says what it sets), the program first.
std::vector<std::string> subjectCommand(const ManifestRow& row, const CohortOptions& o,
                                        const graph::Pipeline& pipeline) {
    std::vector<std::string> argv = {somaProgram(o).string(),
                                     "run",
                                     fs::absolute(pipelineFile(o)).string(),
                                     "--results",
                                     fs::absolute(subjectDir(o.out, row.subject)).string(),
                                     "--cache",
                                     cacheDir(o).string(),
                                     "--jobs",
                                     std::to_string(threadsPerSubject(o)),
                                     "--quiet"};
    std::vector<std::pair<std::string, std::string>> sets = {
        {"scan", row.file.string()}, {"units", row.units}, {"up", row.up}, {"subject", row.subject}};
    if (row.weightKg > 0) sets.emplace_back("weight", fixed(row.weightKg));
    if (row.statureM > 0) sets.emplace_back("stature", fixed(row.statureM));
    if (!row.sex.empty()) sets.emplace_back("sex", row.sex);
    if (!row.landmarks.empty()) sets.emplace_back("landmarks", row.landmarks.string());
    for (const auto& [key, value] : sets)
        if (pipeline.params.count(key)) argv.insert(argv.end(), {"--set", key + "=" + value});
    for (const std::string& kv : o.sets) argv.insert(argv.end(), {"--set", kv});
    return argv;
}

} // namespace

int threadsPerSubject(const CohortOptions& o) {
    if (o.threads > 0) return o.threads;
    return std::max(1, int(std::thread::hardware_concurrency()) / std::max(1, o.jobs));
}

fs::path pipelineFile(const CohortOptions& o) {
    return o.pipeline.empty() ? graph::shippedPipeline("anthropometry_file.yaml") : o.pipeline;
}

SubjectStatus readSubjectStatus(const fs::path& out, const std::string& subject) {
    SubjectStatus s{subject, "not run", "", 0, {}};
    std::ifstream in(subjectDir(out, subject) / "subject.json");
    json j = json::parse(in, nullptr, false);
    if (!j.is_object() || j.value("subject", "") != subject) return s;
    s.status = j.value("status", "failed");
    s.error = j.value("error", "");
    s.seconds = j.value("seconds", 0.0);
    s.results = fs::absolute(out) / j.value("results", "");
    return s;
}

void runSubjects(const Manifest& m, const CohortOptions& o, const graph::Registries& registries) {
    std::set<std::string> only(o.only.begin(), o.only.end());
    std::vector<std::size_t> queue;
    for (std::size_t i = 0; i < m.rows.size(); ++i)
        if (only.empty() || only.erase(m.rows[i].subject)) queue.push_back(i);
    if (!only.empty()) throw CohortError(fmt::format("{}: no subject '{}'", m.file.string(), *only.begin()));
    const graph::Pipeline pipeline = graph::loadPipeline(pipelineFile(o), registries.nodes);
    if (!pipeline.params.count("scan"))
        throw CohortError(fmt::format("{}: the pipeline declares no 'scan' parameter (a cohort sets scan, units "
                                      "and up for each subject)",
                                      pipelineFile(o).string()));
    std::map<pid_t, Running> running;
    std::map<std::size_t, std::vector<std::string>> commands;
    const Clock::time_point start = Clock::now();
    std::size_t next = 0, finished = 0;
    while (next < queue.size() || !running.empty()) {
        while (next < queue.size() && int(running.size()) < std::max(1, o.jobs)) {
            const ManifestRow& row = m.rows[queue[next]];
            const fs::path dir = subjectDir(o.out, row.subject);
            fs::create_directories(dir);
            fs::remove(dir / "subject.json"); // until this run ends, nothing says the subject is done
            commands[queue[next]] = subjectCommand(row, o, pipeline);
            pid_t pid = spawn(commands[queue[next]], dir / "log.txt");
            running[pid] = {queue[next++], pid, Clock::now()};
        }
        int status = 0;
        pid_t pid = waitpid(-1, &status, 0);
        auto it = running.find(pid);
        if (pid < 0 && errno == ECHILD) throw CohortError("the subjects' processes were lost (no child to wait for)");
        if (pid < 0 || it == running.end()) continue; // EINTR, or a process not ours
        const ManifestRow& row = m.rows[it->second.row];
        const fs::path dir = subjectDir(o.out, row.subject);
        const double seconds = std::chrono::duration<double>(Clock::now() - it->second.start).count();
        SubjectStatus s = finish(row, fs::absolute(dir / pipeline.name), status, seconds, dir / "log.txt");
        writeSubjectStatus(o.out, s, commands[it->second.row]);
        running.erase(it);
        if (!o.quiet)
            std::cerr << progressLine(++finished, queue.size(),
                                      std::chrono::duration<double>(Clock::now() - start).count(), s);
    }
}

fs::path writeSnakefile(const Manifest& m, const CohortOptions& o) {
    const std::string soma = shellQuoted(somaProgram(o).string());
    const std::string manifest = shellQuoted(fs::absolute(m.file).string());
    std::ostringstream f;
    f << "# Written by soma cohort --engine snakemake: one job a subject, then the merge.\n"
      << "#   snakemake --snakefile Snakefile --directory . --cores N --keep-going\n"
      << "# A subject whose pipeline fails still ends its job (its subject.json says why), so the merge\n"
      << "# lists it and the other subjects go on.\n"
      << "SUBJECTS = [\n";
    for (const ManifestRow& r : m.rows) f << "    \"" << r.subject << "\",\n";
    f << "]\n\n"
      << "localrules: all, merge\n\n"
      << "rule all:\n    input: \"cohort.csv\"\n\n"
      << "rule subject:\n"
      << "    output: \"subjects/{subject}/subject.json\"\n"
      << "    threads: " << threadsPerSubject(o) << "\n"
      << "    shell: \"" << soma << " cohort " << manifest << " --subject {wildcards.subject} --no-merge --quiet"
      << " --threads {threads} --cache " << shellQuoted(cacheDir(o).string()) << commonArguments(o) << "\"\n\n"
      << "rule merge:\n"
      << "    input: expand(\"subjects/{subject}/subject.json\", subject=SUBJECTS)\n"
      << "    output: \"cohort.csv\"\n"
      << "    shell: \"" << soma << " cohort " << manifest << " --merge-only --quiet" << commonArguments(o);
    for (const std::string& t : o.tables) f << " --table " << shellQuoted(t);
    f << "\"\n";
    fs::path file = o.out / "Snakefile";
    fs::create_directories(o.out);
    graph::writeFileAtomically(file, f.str());
    return file;
}

} // namespace soma::nodes::cohort
