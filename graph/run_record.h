#pragma once
/// \file run_record.h
/// \brief One `soma run`'s record in its results folder, and the rule that the folder holds one
/// run's outputs only.
///
/// A results folder is read by people, who take whatever is in it for the latest result. So
/// every run writes `run.json` there (the pipeline and its content hash, the overrides, each
/// output's file and cache key, start and end times, status, the error of a failed run), and
/// every file an earlier run wrote that this run did not write again moves, with the earlier
/// `run.json`, into `stale/<earlier run id>/`: a failed run leaves only its own record beside
/// `stale/`, never the last good run's numbers as if they were new. Nothing is deleted.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <set>
#include <string>

namespace soma::graph {

/// \brief A run's id: the current time in UTC and the process id, "20261223T220417Z-4242".
std::string newRunId();

/// \brief The current time in UTC, ISO 8601 ("2026-12-23T22:04:17Z").
std::string utcNow();

/// \brief Moves every regular file in `dir` (not its folders) that is not in `keep` (names,
/// relative to `dir`) into `dir/stale/<id>/`, where id is the run named by the `run.json` found
/// there (which moves too), or "unrecorded-<before>" when the folder has no record (or its id is
/// empty or holds '/', '\\' or '.'); an existing stale folder of that id gets ".2", ".3", ...
/// When nothing but a good run's `run.json` would move, nothing moves (the new record replaces
/// it); a failed run's record moves.
/// \param dir     a results folder; nothing happens when it does not exist
/// \param keep    file names this run writes (they are replaced in place)
/// \param before  the id of the run that retires them (names an unrecorded folder's files)
/// \return the folder the files went to, or nothing when there was nothing to move
/// \throw std::filesystem::filesystem_error when a file cannot be moved
std::optional<std::filesystem::path> retireEarlierResults(const std::filesystem::path& dir,
                                                          const std::set<std::string>& keep, const std::string& before);

/// \brief The record in `dir/run.json`, or nothing when there is none or it is not a JSON
/// object (never throws for bad JSON).
/// \param dir a results folder
std::optional<nlohmann::json> readRunRecord(const std::filesystem::path& dir);

/// \brief Writes `record` as `dir/run.json` (atomically: readers see the old record or the new
/// one).
/// \param dir    a results folder; created when missing
/// \param record the run's record
/// \throw std::runtime_error, std::filesystem::filesystem_error as writeFileAtomically
void writeRunRecord(const std::filesystem::path& dir, const nlohmann::json& record);

/// \brief The record of the run that wrote `file`: the `run.json` beside it when its "outputs"
/// object lists the file's name.
/// \param file a result file
/// \return nothing when there is no record, or the record does not list the file
std::optional<nlohmann::json> runRecordFor(const std::filesystem::path& file);

} // namespace soma::graph
