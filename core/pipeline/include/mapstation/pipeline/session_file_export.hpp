#pragma once
// Exporting the files a session refers to: its grid map (the map_server YAML and its image) and
// its coverage plan (CSV). They are copied, each through a temporary file and a rename.
#include <filesystem>
#include <string>
#include <vector>

#include "mapstation/pipeline/export_error.hpp"
#include "mapstation/session/session.hpp"

namespace mapstation::pipeline {

struct FileExportReport {
  std::vector<std::filesystem::path> written;
  std::string summary() const;  // "wrote a.yaml, a.pgm"
};

// Writes `output_yaml` and the image beside it as `<stem of output_yaml><image extension>`; the
// YAML is copied line for line with its `image:` entry pointing at the new image (the other
// entries are not interpreted: io/grid_map_io.hpp reads them). Fails with
// "the session has no grid map yet (run the flatten step)" when there is none.
// `image_format` ".pgm" or ".png" writes the image in that format instead, made from the grid
// (occupied 0, free 254, unknown 205; a source image of that format is still copied as it is);
// "" keeps the session's image format.
FileExportReport exportGridMap(const session::Session& session, const std::filesystem::path& output_yaml,
                               const std::string& image_format = "");

// Copies the plan CSV. Fails with "the session has no plan yet (run the plan step)".
FileExportReport exportPlan(const session::Session& session, const std::filesystem::path& output_csv);

}  // namespace mapstation::pipeline
