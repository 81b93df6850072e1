#pragma once
/// \file landmark_sets.h
/// \brief Named landmark sets without the graph: naming detected markers by the nearest
/// expected position, and reading landmark files a user placed (CSV, JSON, CAESAR .lnd).

#include "io/mesh.h"
#include "nodes/values/landmarks_value.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace soma::landmarks {

struct NamedPosition {
    std::string name;
    std::array<double, 3> position{}; ///< metres
};

// ---- naming markers ------------------------------------------------------------------------

struct LabelParameters {
    double maxDistance = 0.05; ///< m: a marker farther than this from every expected point stays unnamed
    double sigma = 0.02;       ///< m: distance scale of the confidence
};

struct LabelledMarker {
    std::string name;       ///< the expected landmark, "" when unassigned
    std::size_t marker = 0; ///< index into the markers
    double distance = 0;    ///< m, to the expected position
    double confidence = 0;  ///< in [0, 1]
};

struct Labelling {
    std::vector<LabelledMarker> assigned; ///< one per named marker
    std::vector<std::string> missing;     ///< expected names that got no marker (merged ones: `merged`)
    std::vector<std::size_t> unassigned;  ///< markers given no name (off the body, extra dots; not merged)
    std::vector<std::string> merged;      ///< expected names whose nearest marker is a merged dot: not trusted
};

/// \brief Names markers by their expected positions: greedy global assignment by increasing
/// distance (each marker and each name used once).
/// Confidence = exp(-d^2 / 2 sigma^2) x (d2 - d) / (d2 + d), d2 the distance from the expected
/// point to the next-nearest marker: low when the marker is far, or when another is as near.
/// `merged[m]` marks a dot too large for one marker (two touching, or a dark patch): its centre
/// lies between the landmarks, so every name whose nearest marker it is goes to `merged`.
/// \param markers    detected marker positions, metres
/// \param expected   the names and where they are expected, metres
/// \param parameters the largest distance and the confidence's scale (metres)
/// \param merged     one flag per marker, or shorter (missing flags: not merged); empty: none
Labelling labelMarkers(const std::vector<std::array<double, 3>>& markers, const std::vector<NamedPosition>& expected,
                       const LabelParameters& parameters = {}, const std::vector<bool>& merged = {});

/// \brief Stand-ins for landmarks no marker gave: the automatic landmark of the same name (segment.body's
/// crotch, axillae), the vertex from `head_top`. These lie in scanner holes (crotch, armpits, the
/// top of the head), where a dot cannot be seen but the remeshed surface still has the point.
/// \param missing   names no marker gave (Labelling::missing)
/// \param automatic the automatic landmarks (segment.body's), metres
/// \return one stand-in per missing name that has an automatic namesake; the others are left out
std::vector<NamedPosition> automaticStandIns(const std::vector<std::string>& missing,
                                             const std::vector<NamedPosition>& automatic);

/// \brief Stand-ins from the segmented body for fingertips no marker gave. The fingertips face the floor,
/// where a scanner's heads do not look, so their dots are often unseen; the dactylion is then the
/// point of the arm (labels 3 left, 4 right: hw::BodyPart) farthest from the wrist beyond it
/// (along elbow -> wrist), which needs `wrist_l/_r` and `elbow_l/_r` among `named`.
/// \param missing names no marker gave; only dactylion_l and dactylion_r are looked at
/// \param body    the labelled body, metres; without one label per vertex nothing is given
/// \param named   the landmarks named so far, metres
/// \return up to two stand-ins
std::vector<NamedPosition> dactylionStandIns(const std::vector<std::string>& missing, const io::Mesh& body,
                                             const std::vector<NamedPosition>& named);

// ---- landmark files ------------------------------------------------------------------------

/// \brief Names every module knows (the built-in body's and the ISO 7250-1 / ISAK landmarks used by
/// measure.standard), for "unknown landmark" warnings with a nearest-name suggestion.
const std::vector<std::string>& knownLandmarkNames();

struct LandmarkFile {
    std::vector<NamedPosition> points; ///< metres
    /// Per point: the source a CSV's optional `source` column gives (soma writes one), else nullopt.
    std::vector<std::optional<nodes::LandmarkSource>> sources;
    std::vector<std::string> warnings; ///< "file:line: unknown landmark 'x' (did you mean 'y'?)" ...
};

/// \brief Reads a landmark file into metres, by extension: `.csv` (header `name,x,y,z` with
/// optional `[unit]` after each coordinate, which overrides `unit`, and an optional fifth column
/// `source`: marker, automatic, manual, truth or fitted), `.json` ({"units": "mm",
/// "landmarks": [{"name", "position": [x, y, z]}]} or {"name": [x, y, z], ...}), `.lnd` (CAESAR:
/// lines between
/// `AUX =` and `END =`, each `index quality visibility 0 x y z name`, millimetres).
/// `unit` is "mm", "cm", "dm" or "m". Throws std::runtime_error "file:line: message" for an
/// unreadable file, a bad number, a repeated name, or coordinates implausible for a body in the
/// declared unit (e.g. millimetres declared as metres).
/// \param path the file; its extension (.csv, .json, .lnd, any case) picks the reader
/// \param unit "mm", "cm", "dm" or "m"; a .lnd is read as mm unless this says otherwise
/// \return the points in metres, and a warning for each name knownLandmarkNames lacks
/// \throw std::runtime_error "file[:line]: message" for a file that cannot be opened, an unknown
///        extension or unit, a malformed header, row, JSON or .lnd section, an empty file, a bad
///        number or source, a repeated name, or coordinates over 3 m or spanning too little in the unit
LandmarkFile readLandmarkFile(const std::string& path, const std::string& unit);

} // namespace soma::landmarks
