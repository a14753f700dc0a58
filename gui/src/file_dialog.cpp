// The file dialog's model: listing, navigation and the choice (file_dialog.hpp). Every file
// system call takes an error_code: a folder that vanished, cannot be read or is a dangling link
// becomes a message, never an exception out of a frame.
#include <algorithm>
#include <cctype>
#include <system_error>

#include "mapstation/gui/file_dialog.hpp"

namespace mapstation::gui {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

fs::path normal(const fs::path& p) {
  std::error_code ec;
  fs::path absolute = fs::absolute(p, ec);
  if (ec) absolute = p;
  fs::path n = absolute.lexically_normal();
  // "/a/b/" normalises to "/a/b/" (an empty last part): drop it so parent_path() goes up.
  if (n.has_parent_path() && n.filename().empty() && n != n.root_path()) n = n.parent_path();
  return n;
}

bool isFolder(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool pathExists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

// The active filter's extension, "" for all files.
std::string activeExtension(const FileDialog& d) {
  return d.filter >= 0 && d.filter < static_cast<int>(d.extensions.size()) ? d.extensions[static_cast<std::size_t>(d.filter)] : "";
}

void remember(FileDialog& d, const fs::path& folder) {
  const std::string text = folder.string();
  d.recent.erase(std::remove(d.recent.begin(), d.recent.end(), text), d.recent.end());
  d.recent.insert(d.recent.begin(), text);
  if (d.recent.size() > 8) d.recent.resize(8);
}

}  // namespace

void openFileDialog(FileDialog& d, FileDialogMode mode, std::string title, std::string purpose, const fs::path& start,
                    std::vector<std::string> extensions, std::string name) {
  d.mode = mode;
  d.title = std::move(title);
  d.purpose = std::move(purpose);
  d.extensions = std::move(extensions);
  d.filter = 0;
  d.name = std::move(name);
  d.error.clear();
  d.note.clear();
  d.chosen.reset();
  d.open = true;
  std::error_code ec;
  fs::path at = start.empty() ? fs::current_path(ec) : normal(start);
  if (!at.empty() && pathExists(at) && !isFolder(at)) at = at.parent_path();
  // A path that does not exist yet (a new export folder): the nearest parent that does.
  while (!at.empty() && !isFolder(at) && at.has_parent_path() && at.parent_path() != at) at = at.parent_path();
  if (at.empty() || !navigateTo(d, at)) {
    const std::string why = d.error;
    navigateTo(d, fs::current_path(ec));
    d.error = why;
  }
}

bool navigateTo(FileDialog& d, const fs::path& target) {
  const fs::path folder = normal(target);
  std::error_code ec;
  if (!fs::exists(folder, ec)) {
    d.error = "no such folder: " + folder.string();
    return false;
  }
  if (!fs::is_directory(folder, ec)) {
    d.error = folder.string() + " is not a folder";
    return false;
  }
  std::vector<FileDialogEntry> entries;
  fs::directory_iterator it(folder, ec);  // no skip_permission_denied: an unreadable folder must say so
  if (ec) {
    d.error = "cannot read " + folder.string() + ": " + ec.message();
    return false;
  }
  for (const fs::directory_iterator end; it != end; it.increment(ec)) {
    if (ec) {
      d.error = "cannot read all of " + folder.string() + ": " + ec.message();
      break;
    }
    FileDialogEntry e;
    e.name = it->path().filename().string();
    std::error_code entry_ec;
    e.is_folder = it->is_directory(entry_ec);  // follows links; a dangling one is a file
    if (e.is_folder) {
      e.is_session = fs::is_regular_file(it->path() / "session.json", entry_ec);
    } else {
      const auto size = it->file_size(entry_ec);
      e.size = entry_ec ? 0 : size;
    }
    entries.push_back(std::move(e));
  }
  std::sort(entries.begin(), entries.end(), [](const FileDialogEntry& a, const FileDialogEntry& b) {
    if (a.is_folder != b.is_folder) return a.is_folder;
    return a.name < b.name;
  });
  if (!ec) d.error.clear();
  d.folder = folder;
  d.entries = std::move(entries);
  d.path_text = folder.string();
  return true;
}

void refreshListing(FileDialog& d) { navigateTo(d, d.folder); }

bool goToParent(FileDialog& d) {
  if (!d.folder.has_parent_path() || d.folder.parent_path() == d.folder) return false;
  return navigateTo(d, d.folder.parent_path());
}

bool enterFolder(FileDialog& d, const std::string& name) { return navigateTo(d, d.folder / name); }

bool goToTypedPath(FileDialog& d) {
  if (d.path_text.empty()) {
    d.error = "type a folder";
    return false;
  }
  const fs::path typed = normal(d.path_text);
  if (isFolder(typed)) return navigateTo(d, typed);
  const bool saving = d.mode != FileDialogMode::PickFolder;
  const fs::path parent = typed.parent_path();
  if (saving && !parent.empty() && isFolder(parent) && (!pathExists(typed) || d.mode == FileDialogMode::SaveFile)) {
    const std::string leaf = typed.filename().string();
    if (!navigateTo(d, parent)) return false;
    d.name = leaf;
    return true;
  }
  if (pathExists(typed)) {
    d.error = typed.string() + " is not a folder";
  } else {
    d.error = "no such folder: " + typed.string();
  }
  return false;
}

bool entryShown(const FileDialog& d, const FileDialogEntry& e) {
  if (!d.show_hidden && !e.name.empty() && e.name[0] == '.') return false;
  if (e.is_folder) return true;
  if (d.mode != FileDialogMode::SaveFile) return false;
  const std::string ext = activeExtension(d);
  return ext.empty() || lower(fs::path(e.name).extension().string()) == ext;
}

std::optional<fs::path> pendingChoice(const FileDialog& d, std::string* why) {
  const auto fail = [why](std::string text) -> std::optional<fs::path> {
    if (why) *why = std::move(text);
    return std::nullopt;
  };
  if (why) why->clear();
  if (d.folder.empty() || !isFolder(d.folder)) return fail("the folder shown does not exist any more");
  switch (d.mode) {
    case FileDialogMode::PickFolder:
      if (!pathExists(d.folder / "session.json")) return fail("no session.json in " + d.folder.string() + ": open a session folder");
      return d.folder;
    case FileDialogMode::SaveFolder: {
      if (d.name.empty()) return d.folder;
      if (d.name.find('/') != std::string::npos) return fail("a folder name has no '/': type a path above instead");
      const fs::path target = d.folder / d.name;
      if (pathExists(target) && !isFolder(target)) return fail(target.string() + " is a file, not a folder");
      return target;
    }
    case FileDialogMode::SaveFile: {
      if (d.name.empty()) return fail("type a file name");
      if (d.name.find('/') != std::string::npos) return fail("a file name has no '/': type a path above instead");
      fs::path target = d.folder / d.name;
      const std::string ext = activeExtension(d);
      if (!ext.empty() && lower(target.extension().string()) != ext) target += ext;
      if (isFolder(target)) return fail(target.string() + " is a folder");
      return target;
    }
  }
  return fail("unknown mode");
}

bool choose(FileDialog& d) {
  std::string why;
  const auto path = pendingChoice(d, &why);
  if (!path) {
    d.error = why;
    return false;
  }
  d.chosen = *path;
  d.error.clear();
  remember(d, d.folder);
  d.open = false;
  return true;
}

std::optional<fs::path> takeChoice(FileDialog& d) {
  auto chosen = std::move(d.chosen);
  d.chosen.reset();
  return chosen;
}

}  // namespace mapstation::gui
