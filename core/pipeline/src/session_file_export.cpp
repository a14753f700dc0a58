#include "mapstation/pipeline/session_file_export.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>

#include "mapstation/io/atomic_file.hpp"
#include "mapstation/io/error.hpp"
#include "mapstation/io/png_writer.hpp"
#include "mapstation/io/text_reader.hpp"
#include "mapstation/session/session_parts.hpp"

namespace mapstation::pipeline {
namespace {

namespace fs = std::filesystem;

// Copying a file onto itself through a temporary would be harmless but is surely a mistake.
void refuseSameFile(const fs::path& source, const fs::path& output) {
  std::error_code ec;
  if (fs::exists(output, ec) && fs::equivalent(source, output, ec)) {
    io::fail(output, "is the session's own file; choose another output");
  }
}

void copyFileAtomically(const fs::path& source, const fs::path& output) {
  refuseSameFile(source, output);
  io::writeFileAtomically(output, io::readWholeFile(source));
}

// The value of a top-level `image:` entry of a map_server YAML (quotes and a trailing comment
// removed), or nullopt when `line` is not that entry.
std::optional<std::string> imageEntry(const std::string& line) {
  if (line.rfind("image", 0) != 0) return std::nullopt;
  std::string_view rest = io::trim(std::string_view(line).substr(5));
  if (rest.empty() || rest.front() != ':') return std::nullopt;
  rest = io::trim(rest.substr(1));
  if (!rest.empty() && (rest.front() == '"' || rest.front() == '\'')) {
    const std::size_t close = rest.find(rest.front(), 1);
    return std::string(rest.substr(1, close == std::string_view::npos ? std::string_view::npos : close - 1));
  }
  if (const std::size_t comment = rest.find(" #"); comment != std::string_view::npos) {
    rest = io::trim(rest.substr(0, comment));
  }
  return std::string(rest);
}

// The GUI exports a session whose grid or plan may be edited in memory and not saved yet: that
// content is exported, not the older file it will replace. A session read from disk (the CLI)
// holds none, so its files are copied.
bool gridOnlyInMemory(const session::Session& session) {
  const auto& d = session.on_disk;
  return session.grid_data && (d.grid_revision != session.revisions.grid || d.grid_map != session.grid_map);
}
bool planOnlyInMemory(const session::Session& session) {
  const auto& d = session.on_disk;
  return session.plan_data && (d.plan_revision != session.revisions.plan || d.plan != session.plan);
}

// The grid's image and YAML as io::gridMapFiles makes them (PGM), or with the image as a grey PNG
// of the same pixels and the YAML naming it.
std::vector<io::GridMapFile> convertedGridFiles(const geometry::OccupancyGrid& grid, const fs::path& output_yaml,
                                                const std::string& image_format) {
  std::vector<io::GridMapFile> files = io::gridMapFiles(output_yaml, grid);  // image, then YAML
  if (image_format == ".pgm") return files;
  const std::string& pgm = files[0].bytes;
  const std::size_t pixels = static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height);
  const std::vector<std::uint8_t> grey(pgm.end() - static_cast<std::ptrdiff_t>(pixels), pgm.end());
  files[0].path.replace_extension(".png");
  files[0].bytes = io::encodePng(files[0].path, grid.width, grid.height, 1, grey);
  std::string& yaml = files[1].bytes;
  const std::string old_entry = "image: " + output_yaml.stem().string() + ".pgm";
  yaml.replace(yaml.find(old_entry), old_entry.size(), "image: " + files[0].path.filename().string());
  return files;
}

// Writes each file atomically in the order given (the image before the YAML naming it); the report
// names the YAML first, as the copy does.
FileExportReport writeGridFilesInOrder(const std::vector<io::GridMapFile>& files, const fs::path& output_yaml) {
  FileExportReport report;
  for (const auto& file : files) {
    io::writeFileAtomically(file.path, file.bytes);
    report.written.push_back(file.path);
  }
  std::stable_partition(report.written.begin(), report.written.end(), [&](const fs::path& p) { return p == output_yaml; });
  return report;
}

}  // namespace

std::string FileExportReport::summary() const {
  std::string text = "wrote";
  for (std::size_t i = 0; i < written.size(); ++i) text += (i ? ", " : " ") + written[i].string();
  return text;
}

FileExportReport exportGridMap(const session::Session& session, const fs::path& output_yaml,
                               const std::string& image_format) {
  if (session.grid_map.empty()) throw ExportError("the session has no grid map yet (run the flatten step)");
  if (!image_format.empty() && image_format != ".pgm" && image_format != ".png") {
    throw ExportError("the grid image is written as .pgm or .png, not '" + image_format + "'");
  }
  const fs::path source_yaml = session.resolve(session.grid_map);
  refuseSameFile(source_yaml, output_yaml);
  // Another image format than the session's (or the grid edited in memory and a format asked):
  // the image is made from the grid.
  if (!image_format.empty()) {
    std::string source_format;
    if (!gridOnlyInMemory(session)) {
      std::string image = io::readGridMapYaml(source_yaml).image;
      std::transform(image.begin(), image.end(), image.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      source_format = fs::path(image).extension().string();
    }
    if (source_format != image_format) {
      const auto layers = session::gridOf(session);
      return writeGridFilesInOrder(convertedGridFiles(layers->grid, output_yaml, image_format), output_yaml);
    }
  }
  if (gridOnlyInMemory(session)) {
    return writeGridFilesInOrder(session::gridFiles(*session.grid_data, output_yaml, false), output_yaml);
  }

  // Copy the YAML line for line, remembering the image it names and pointing it at the new one.
  // The new image sits beside the new YAML under the YAML's stem, so the pair stays together.
  std::vector<std::string> lines;
  std::optional<std::size_t> image_line;
  std::string image_value;
  io::TextReader reader(source_yaml);
  std::string line;
  while (reader.next(line)) {
    if (auto value = imageEntry(line)) {
      if (image_line) reader.fail("more than one 'image:' entry");
      if (value->empty()) reader.fail("the 'image:' entry names no file");
      image_line = lines.size();
      image_value = *value;
    }
    lines.push_back(line);
  }
  if (!image_line) io::fail(source_yaml, "no top-level 'image:' entry (a map_server YAML names its image)");

  // map_server resolves a relative image against the YAML's folder.
  const fs::path image_in_yaml(image_value);
  const fs::path source_image =
      image_in_yaml.is_absolute() ? image_in_yaml : source_yaml.parent_path() / image_in_yaml;
  const std::string image_name = output_yaml.stem().string() + source_image.extension().string();
  const fs::path output_image = output_yaml.parent_path() / image_name;
  lines[*image_line] = "image: " + image_name;
  std::ostringstream rewritten;
  for (const auto& l : lines) rewritten << l << '\n';

  // Image first: a YAML must never point at an image that is not there yet.
  copyFileAtomically(source_image, output_image);
  io::writeFileAtomically(output_yaml, rewritten.str());
  return {{output_yaml, output_image}};
}

FileExportReport exportPlan(const session::Session& session, const fs::path& output_csv) {
  if (session.plan.empty()) throw ExportError("the session has no plan yet (run the plan step)");
  if (planOnlyInMemory(session)) {
    refuseSameFile(session.resolve(session.plan), output_csv);
    io::writeFileAtomically(output_csv, session.plan_data->csv);
  } else {
    copyFileAtomically(session.resolve(session.plan), output_csv);
  }
  return {{output_csv}};
}

}  // namespace mapstation::pipeline
