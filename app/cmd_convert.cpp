// `mapstation convert IN OUT`: a point file from one format to another (flags -> ConvertOptions;
// the work is core/io's convertPointCloud).
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "flags.hpp"
#include "mapstation/io/cloud_convert.hpp"
#include "mapstation/io/error.hpp"

namespace mapstation::app {
namespace {

const char* const kSynopsis =
    "usage: mapstation convert IN OUT [--force] [--las-version 1.2|1.3|1.4] [--point-format N] [--scale M]\n"
    "                               [--pcd-encoding ascii|binary|binary_compressed] [--ply-ascii]\n"
    "                               [--double] [--bin-layout xyzi|xyz] [--out-bin-layout xyzi|xyz]\n"
    "\n"
    "Converts a point file to another format, chosen by OUT's extension: .pcd .ply .las .laz .bin\n"
    "(KITTI float32 records). Coordinates are kept, and intensity, per-point time (LAS gps_time)\n"
    "and colour when OUT's format holds them; values are kept as stored (a LAS gps_time stays\n"
    "absolute, a PCD time stays an offset). Prints one line: the points, the fields kept and the\n"
    "fields OUT's format drops. OUT is written through a temporary file: a failure leaves it as it was.\n"
    "An existing OUT is refused unless --force; OUT being IN itself is refused always.\n"
    "\n";

std::optional<io::KittiBinLayout> layoutFromName(const std::string& name) {
  if (name == "xyzi") return io::KittiBinLayout::XyzIntensity;
  if (name == "xyz") return io::KittiBinLayout::Xyz;
  return std::nullopt;
}

std::optional<io::PcdEncoding> pcdEncodingFromName(const std::string& name) {
  if (name == "ascii") return io::PcdEncoding::Ascii;
  if (name == "binary") return io::PcdEncoding::Binary;
  if (name == "binary_compressed") return io::PcdEncoding::BinaryCompressed;
  return std::nullopt;
}

std::optional<int> lasVersionFromName(const std::string& name) {
  if (name == "1.2") return 2;
  if (name == "1.3") return 3;
  if (name == "1.4") return 4;
  return std::nullopt;
}

// The flags, writing into `options` and `files` (declared once for parsing and the usage text).
Flags convertFlags(io::ConvertOptions& options, std::vector<std::string>& files) {
  Flags f;
  f.positionals(&files);
  f.choice("--las-version", "V", "LAS/LAZ version of OUT: 1.2 (default), 1.3 or 1.4", "1.2, 1.3 or 1.4",
           lasVersionFromName, &options.write.las_version_minor, "LAS version")
      .onlyOnce();
  f.integer<int>("--point-format", "N",
                 "LAS/LAZ point data format: 0-3 (any version) or 6-8 (1.4); default:\n"
                 "the smallest that keeps IN's fields (0-3; 6 or 7 with 1.4)",
                 [&options](int n) { options.las_point_format = n; }, FlagBounds::between(0, 10),
                 "a point format (0-3, 6-8)")
      .onlyOnce();
  f.number("--scale", "M", "LAS/LAZ coordinate resolution in metres (default 0.001)", &options.write.las_scale,
           FlagBounds::positive(), "a positive number of metres")
      .onlyOnce();
  f.choice("--pcd-encoding", "E", "PCD data: ascii, binary (default) or binary_compressed",
           "ascii, binary or binary_compressed", pcdEncodingFromName, &options.write.pcd_encoding, "PCD encoding")
      .onlyOnce();
  f.toggle("--ply-ascii", "write PLY as ASCII (default binary little-endian)",
           [&options] { options.write.ply_binary = false; });
  f.toggle("--double", "PCD/PLY: store x y z as float64 (georeferenced clouds; default float32)",
           &options.write.pcd_ply_double_coordinates);
  f.choice("--bin-layout", "L", "IN's KITTI .bin records: xyzi (16 bytes, default) or xyz (12 bytes)", "xyzi or xyz",
           layoutFromName, &options.read.kitti_layout, "KITTI layout")
      .onlyOnce();
  f.choice("--out-bin-layout", "L", "OUT's KITTI .bin records: xyzi (default) or xyz", "xyzi or xyz", layoutFromName,
           &options.write.kitti_layout, "KITTI layout")
      .onlyOnce();
  f.toggle("--force", "replace an existing OUT", &options.force);
  return f;
}

std::string convertUsage() {
  io::ConvertOptions unused;
  std::vector<std::string> files;
  return kSynopsis + convertFlags(unused, files).help();
}

const Command kCommand{
    "convert", "convert a point file between PCD, PLY, LAS, LAZ and KITTI .bin", convertUsage(),
    [](const std::vector<std::string>& args) -> int {
      io::ConvertOptions options;
      std::vector<std::string> files;
      if (const std::string problem = convertFlags(options, files).parse(args); !problem.empty()) {
        return usageError(kCommand, problem);
      }
      if (files.size() != 2) {
        return usageError(kCommand, "expected IN and OUT, got " + std::to_string(files.size()) + " file" +
                                        (files.size() == 1 ? "" : "s"));
      }
      if (const std::string problem = options.validate(); !problem.empty()) return usageError(kCommand, problem);
      try {
        const io::ConvertResult result = io::convertPointCloud(files[0], files[1], options);
        for (const auto& w : result.warnings) std::cerr << "mapstation convert: warning: " << w << "\n";
        std::cout << "wrote " << files[1] << ": " << result.summary() << "\n";
        return 0;
      } catch (const io::IoError& e) {
        std::cerr << "mapstation convert: " << e.what() << "\n";
        return 1;
      }
    }};

const bool registered = registerCommand(kCommand);

}  // namespace
}  // namespace mapstation::app
