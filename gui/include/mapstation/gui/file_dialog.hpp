#pragma once
// The file dialog of Open (a session folder), Save as (a folder, new or not) and Export (a file
// to write): a listing of one folder with navigation (parent, entering a folder, a typed path,
// the recent folders), a filter by extension and a name field for saving. Written here on ImGui
// (no dependency). The model (this header's functions but drawFileDialog) does the file system
// work and never throws: an unreadable folder or a path that does not exist leaves the listing
// as it was and says why in `error`.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mapstation::gui {

struct PanelState;

enum class FileDialogMode {
  PickFolder,  // an existing folder (Open: a session folder, marked when it holds session.json)
  SaveFolder,  // a folder to write into: the one shown, or a new one named in the name field
  SaveFile,    // a file to write: the folder shown and the name field (the filter's extension added)
};

struct FileDialogEntry {
  std::string name;
  bool is_folder = false;
  bool is_session = false;  // a folder holding session.json
  std::uintmax_t size = 0;  // files
};

struct FileDialog {
  // What it is for: set by openFileDialog.
  FileDialogMode mode = FileDialogMode::PickFolder;
  std::string title;
  std::string purpose;                  // the caller's tag ("open", "save_as", "export"), returned with the choice
  std::vector<std::string> extensions;  // SaveFile filters (".pcd", ...); the listing shows files of the active one
  int filter = 0;                       // index into extensions; == extensions.size(): all files

  bool open = false;
  std::filesystem::path folder;  // the folder listed (absolute, normal)
  std::vector<FileDialogEntry> entries;  // folders first, then files, each by name
  std::string path_text;   // the path field (Enter or Go navigates to it)
  std::string name;        // SaveFile: the file name; SaveFolder: a new folder inside `folder` (may be empty)
  std::string error;       // why the last navigation or choice failed ("" when it did not)
  std::string note;        // a remark on the choice about to be made ("replaces the existing file")
  std::vector<std::string> recent;  // folders chosen before, most recent first (kept across openings)
  bool show_hidden = false;

  std::optional<std::filesystem::path> chosen;  // set by choose() until taken
};

// Opens the dialog on `start` (its folder when it is a file; the nearest existing parent when it
// does not exist; the working folder when empty). `name`: the name field's first text.
void openFileDialog(FileDialog& dialog, FileDialogMode mode, std::string title, std::string purpose,
                    const std::filesystem::path& start, std::vector<std::string> extensions = {}, std::string name = {});
// Lists `folder`. False (and `error` set, the listing unchanged) when it does not exist, is not a
// folder or cannot be read.
bool navigateTo(FileDialog& dialog, const std::filesystem::path& folder);
bool goToParent(FileDialog& dialog);
bool enterFolder(FileDialog& dialog, const std::string& name);
// The typed path: a folder is listed; in SaveFile / SaveFolder mode a path whose parent exists
// lists the parent with the last part in the name field (a file, or the new folder).
bool goToTypedPath(FileDialog& dialog);
void refreshListing(FileDialog& dialog);
// The entries the listing shows (the filter applied; folders only in the folder modes).
bool entryShown(const FileDialog& dialog, const FileDialogEntry& entry);
// The path the dialog would return now, or why not (in `why`).
std::optional<std::filesystem::path> pendingChoice(const FileDialog& dialog, std::string* why);
// Accepts pendingChoice: sets `chosen`, remembers the folder in `recent`, closes. False (with
// `error`) when there is nothing valid to choose.
bool choose(FileDialog& dialog);
// The choice once (and resets it): what the caller does with it depends on `purpose`.
std::optional<std::filesystem::path> takeChoice(FileDialog& dialog);

// The dialog's window (when open); records hit boxes "filedialog/..." in `state`.
void drawFileDialog(FileDialog& dialog, PanelState& state);

}  // namespace mapstation::gui
