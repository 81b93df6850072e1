#pragma once
/// \file device.h
/// \brief Where scans come from: a Device acquires one scan mesh (and, for virtual devices,
/// the ground truth beside it). File devices and the virtual scanner stand side by side;
/// hardware drivers would implement the same interface.

#include "hw/scanner/scanner.h"
#include "io/mesh_io.h"

#include <memory>
#include <optional>
#include <string>

namespace soma::hw {

struct Acquisition {
    io::Mesh scan;                ///< metres, z up
    std::optional<Subject> truth; ///< only a virtual device knows it
    std::string device;           ///< a one-line description of what produced the scan
};

class Device {
public:
    virtual ~Device() = default;
    /// \brief A one-line description of the device.
    virtual std::string name() const = 0;
    /// \brief Takes one scan.
    virtual Acquisition acquire() = 0;
};

/// Reads a scanner's export file (PLY, OBJ, OFF, STL, XYZ) with declared units and up axis.
class FileDevice : public Device {
public:
    /// \param path    the export file
    /// \param options its units and up axis (declared or Auto)
    FileDevice(std::string path, io::ReadOptions options) : path_(std::move(path)), options_(std::move(options)) {}
    std::string name() const override { return "file " + path_; }
    /// \brief Reads the file (io::readMesh); no truth.
    /// \throw io::MeshIoError as io::readMesh does
    Acquisition acquire() override { return {io::readMesh(path_, options_), std::nullopt, name()}; }

private:
    std::string path_;
    io::ReadOptions options_;
};

/// The virtual structured-light scanner pointed at a virtual subject.
class VirtualScannerDevice : public Device {
public:
    /// \param subject    the subject scanned (its mesh is the truth)
    /// \param parameters the scanner's heads, images, noise and defects
    /// \param seed       the noise and defect draw; the same seed gives the same scan
    VirtualScannerDevice(Subject subject, ScannerParameters parameters, std::uint64_t seed)
        : subject_(std::move(subject)), parameters_(std::move(parameters)), seed_(seed) {}
    std::string name() const override {
        return "virtual scanner (" + std::to_string(parameters_.columns * parameters_.headHeights.size()) +
               " heads, seed " + std::to_string(seed_) + ") on " + subject_.name;
    }
    Acquisition acquire() override {
        Scan scan = scanSubject(subject_, parameters_, seed_);
        return {std::move(scan.mesh), subject_, name()};
    }

private:
    Subject subject_;
    ScannerParameters parameters_;
    std::uint64_t seed_;
};

} // namespace soma::hw
