// The file dialog: its model on a scratch folder tree (listing, filters, navigation, typed paths,
// the choice in each mode, unreadable and missing folders), and through the GUI test driver:
// opening a session by navigating, Save as into a new folder, a bad typed path shown as an error,
// and the screenshot screenshots/file_dialog.png (MAPSTATION_FILE_DIALOG_SHOT names where).
#include <gtest/gtest.h>
#include <imgui.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "gui_test_driver.hpp"
#include "gui_test_session.hpp"
#include "mapstation/gui/file_dialog.hpp"
#include "mapstation/gui/png_image.hpp"
#include "test_data.hpp"

namespace mapstation::gui {
namespace {

namespace fs = std::filesystem;
using Driver = test::GuiTestDriver;

void touch(const fs::path& file, const std::string& text = "x") { std::ofstream(file) << text; }

std::vector<std::string> shownNames(const FileDialog& d) {
  std::vector<std::string> names;
  for (const auto& e : d.entries) {
    if (entryShown(d, e)) names.push_back(e.name);
  }
  return names;
}

// root/ a/ (a session), b/, .hidden/, map.pcd, notes.txt, z.PCD
fs::path tree(const std::string& name) {
  const auto root = test::freshTempDir(name);
  fs::create_directories(root / "a");
  touch(root / "a" / "session.json", "{}");
  fs::create_directories(root / "b");
  fs::create_directories(root / ".hidden");
  touch(root / "map.pcd");
  touch(root / "notes.txt");
  touch(root / "z.PCD");
  return root;
}

TEST(FileDialogModel, ListsFoldersFirstFiltersByExtensionAndMarksSessions) {
  const auto root = tree("file_dialog_list");
  FileDialog d;
  openFileDialog(d, FileDialogMode::SaveFile, "Export", "export", root, {".pcd", ".ply"}, "out");
  EXPECT_EQ(d.folder, root);
  EXPECT_EQ(shownNames(d), (std::vector<std::string>{"a", "b", "map.pcd", "z.PCD"}));
  ASSERT_EQ(d.entries.front().name, ".hidden");  // listed, not shown
  EXPECT_TRUE(std::find_if(d.entries.begin(), d.entries.end(), [](const auto& e) { return e.name == "a"; })->is_session);
  d.filter = 2;  // all files
  EXPECT_EQ(shownNames(d), (std::vector<std::string>{"a", "b", "map.pcd", "notes.txt", "z.PCD"}));
  d.show_hidden = true;
  EXPECT_EQ(shownNames(d).front(), ".hidden");
  // The folder modes list folders only.
  openFileDialog(d, FileDialogMode::PickFolder, "Open", "open", root);
  d.show_hidden = false;
  EXPECT_EQ(shownNames(d), (std::vector<std::string>{"a", "b"}));
}

TEST(FileDialogModel, NavigatesAndChoosesInEachMode) {
  const auto root = tree("file_dialog_nav");
  FileDialog d;
  // Open: only a folder holding session.json can be chosen.
  openFileDialog(d, FileDialogMode::PickFolder, "Open", "open", root / "b");
  std::string why;
  EXPECT_FALSE(pendingChoice(d, &why));
  EXPECT_NE(why.find("no session.json"), std::string::npos);
  EXPECT_FALSE(choose(d));
  EXPECT_TRUE(d.open);
  ASSERT_TRUE(goToParent(d));
  EXPECT_EQ(d.folder, root);
  ASSERT_TRUE(enterFolder(d, "a"));
  ASSERT_TRUE(choose(d));
  EXPECT_FALSE(d.open);
  EXPECT_EQ(takeChoice(d), root / "a");
  EXPECT_FALSE(takeChoice(d));
  EXPECT_EQ(d.recent.front(), (root / "a").string());

  // Save as: the folder shown, or a new one named.
  openFileDialog(d, FileDialogMode::SaveFolder, "Save as", "save_as", root);
  EXPECT_EQ(pendingChoice(d, nullptr), root);
  d.name = "new-session";
  EXPECT_EQ(pendingChoice(d, nullptr), root / "new-session");
  d.name = "map.pcd";  // a file
  EXPECT_FALSE(pendingChoice(d, &why));
  EXPECT_NE(why.find("is a file"), std::string::npos);
  // A typed path that does not exist yet: its parent listed, the new folder in the name.
  d.path_text = (root / "b" / "fresh").string();
  ASSERT_TRUE(goToTypedPath(d));
  EXPECT_EQ(d.folder, root / "b");
  EXPECT_EQ(d.name, "fresh");

  // Export: the filter's extension is added to a bare name; a typed file path splits.
  openFileDialog(d, FileDialogMode::SaveFile, "Export", "export", root / "map.pcd", {".ply"}, "");
  EXPECT_EQ(d.folder, root);
  EXPECT_FALSE(pendingChoice(d, &why));
  EXPECT_EQ(why, "type a file name");
  d.name = "out";
  EXPECT_EQ(pendingChoice(d, nullptr), root / "out.ply");
  d.name = "out.PLY";
  EXPECT_EQ(pendingChoice(d, nullptr), root / "out.PLY");
  d.path_text = (root / "a" / "cloud.ply").string();
  ASSERT_TRUE(goToTypedPath(d));
  EXPECT_EQ(d.folder, root / "a");
  EXPECT_EQ(d.name, "cloud.ply");
  // A start that does not exist opens its nearest existing parent.
  openFileDialog(d, FileDialogMode::SaveFile, "Export", "export", root / "gone" / "deeper" / "x.ply", {".ply"});
  EXPECT_EQ(d.folder, root);
}

TEST(FileDialogModel, MissingAndUnreadableFoldersAreMessagesAndKeepTheListing) {
  const auto root = tree("file_dialog_bad");
  FileDialog d;
  openFileDialog(d, FileDialogMode::PickFolder, "Open", "open", root);
  const auto before = d.entries.size();
  EXPECT_FALSE(navigateTo(d, root / "no" / "such"));
  EXPECT_EQ(d.error, "no such folder: " + (root / "no" / "such").string());
  EXPECT_EQ(d.folder, root);
  EXPECT_EQ(d.entries.size(), before);
  d.path_text = (root / "notes.txt").string();
  EXPECT_FALSE(goToTypedPath(d));
  EXPECT_EQ(d.error, (root / "notes.txt").string() + " is not a folder");
  EXPECT_TRUE(navigateTo(d, root / "b"));
  EXPECT_EQ(d.error, "");
  // A folder removed while shown: choosing says so.
  fs::remove(root / "b");
  EXPECT_FALSE(choose(d));
  EXPECT_EQ(d.error, "the folder shown does not exist any more");
  // Unreadable: root reads every folder whatever its mode, so this part needs another user.
  fs::create_directories(root / "locked");
  fs::permissions(root / "locked", fs::perms::none);
  // Root reads a folder of mode 000: the check then runs as "nobody" for the call (seteuid keeps
  // the saved uid, so root comes back).
  const bool as_root = geteuid() == 0;
  if (as_root) {
    ASSERT_EQ(seteuid(65534), 0);
  }
  const bool listed = navigateTo(d, root / "locked");
  if (as_root) {
    ASSERT_EQ(seteuid(0), 0);
  }
  EXPECT_FALSE(listed);
  EXPECT_NE(d.error.find("cannot read " + (root / "locked").string()), std::string::npos) << d.error;
  EXPECT_EQ(d.folder, root / "b");
  fs::permissions(root / "locked", fs::perms::owner_all);
}

Driver makeDriver() { return Driver(test::guiTestPipeline(), test::ClickScroll::IntoPanel); }

using test::typeInto;

TEST(FileDialogGui, OpensASessionByNavigatingTheDialog) {
  const auto root = test::freshTempDir("file_dialog_open");
  test::makeGuiTestSession(root / "first", 3, 0);
  test::makeGuiTestSession(root / "second", 4, 1);
  Driver d = makeDriver();
  ASSERT_TRUE(d.app->openSession(root / "first"));
  d.waitForClouds();
  ASSERT_TRUE(d.click("session/open_dialog"));
  ASSERT_TRUE(d.app->state().file_dialog.open);
  EXPECT_EQ(d.app->state().file_dialog.folder, root / "first");
  d.click("filedialog/parent");
  EXPECT_EQ(d.app->state().file_dialog.folder, root);
  ASSERT_TRUE(d.click("filedialog/entry/second"));
  EXPECT_EQ(d.app->state().file_dialog.folder, root / "second");
  ASSERT_TRUE(d.click("filedialog/ok"));
  d.frames(2);
  EXPECT_FALSE(d.app->state().file_dialog.open);
  EXPECT_EQ(fs::absolute(d.app->session().folder).lexically_normal(), root / "second");
  EXPECT_EQ(d.app->session().scans.size(), 4u);
  // The recent folders now hold where it was chosen: the next opening offers it.
  d.click("session/open_dialog");
  EXPECT_EQ(d.app->state().file_dialog.recent.front(), (root / "second").string());
  d.click("filedialog/cancel");
  EXPECT_FALSE(d.app->state().file_dialog.open);
}

TEST(FileDialogGui, SavesAsIntoANewFolderNamedInTheDialog) {
  const auto root = test::freshTempDir("file_dialog_save_as");
  test::makeGuiTestSession(root / "original", 3, 1);
  Driver d = makeDriver();
  ASSERT_TRUE(d.app->openSession(root / "original"));
  d.waitForClouds();
  d.click("loops/row/1");
  d.click("loops/accept");  // an unsaved change
  ASSERT_FALSE(d.app->stack().isClean());
  ASSERT_TRUE(d.click("session/save_as_dialog"));
  ASSERT_TRUE(d.app->state().file_dialog.open);
  EXPECT_EQ(d.app->state().file_dialog.folder, root);
  typeInto(d, "filedialog/name", "copy");
  ASSERT_TRUE(d.click("filedialog/ok"));
  d.frames(2);
  ASSERT_TRUE(fs::exists(root / "copy" / "session.json"));
  EXPECT_TRUE(d.app->stack().isClean());
  EXPECT_EQ(fs::absolute(d.app->session().folder).lexically_normal(), root / "copy");
  EXPECT_EQ(session::loadSession(root / "copy").findLoop(1)->status, session::LoopStatus::Accepted);
  EXPECT_EQ(session::loadSession(root / "original").findLoop(1)->status, session::LoopStatus::Proposed);
}

TEST(FileDialogGui, ABadTypedPathShowsTheErrorAndKeepsTheListing) {
  const auto root = tree("file_dialog_gui_bad");
  test::makeGuiTestSession(root / "s", 3, 0);
  Driver d = makeDriver();
  ASSERT_TRUE(d.app->openSession(root / "s"));
  d.waitForClouds();
  d.click("session/open_dialog");
  d.click("filedialog/parent");
  ASSERT_EQ(d.app->state().file_dialog.folder, root);
  typeInto(d, "filedialog/path", "/no/such/folder", /*enter=*/true);
  const FileDialog& dialog = d.app->state().file_dialog;
  EXPECT_TRUE(dialog.open);
  EXPECT_EQ(dialog.error, "no such folder: /no/such/folder");
  EXPECT_EQ(dialog.folder, root);
  // The message is drawn (a line of its own under the path field) and the listing still is.
  ASSERT_TRUE(d.has("filedialog/error"));
  const auto box = d.box("filedialog/error");
  EXPECT_GT(box[2] - box[0], 100.f);
  EXPECT_TRUE(d.has("filedialog/entry/a"));
  // Open is refused here (no session.json), with the reason; the session stays.
  EXPECT_FALSE(pendingChoice(dialog, nullptr));
  d.click("filedialog/ok");
  EXPECT_TRUE(dialog.open);
  EXPECT_EQ(fs::absolute(d.app->session().folder).lexically_normal(), root / "s");
}

// The dialog over the demo-like test session, saved as a PNG (the real render, headless).
TEST(FileDialogGui, Screenshot) {
  const auto root = test::freshTempDir("file_dialog_shot");
  test::makeGuiTestSession(root / "garage", 6, 2);
  test::makeGuiTestSession(root / "office", 3, 0);
  fs::create_directories(root / "exports");
  touch(root / "exports" / "garage-map.laz", std::string(120000, 'x'));
  touch(root / "exports" / "garage-map.pcd", std::string(900000, 'x'));
  touch(root / "exports" / "garage-refined.txt");
  touch(root / "garage-map-voxel10cm.pcd", std::string(2400000, 'x'));
  touch(root / "notes.txt");
  Driver d = makeDriver();
  ASSERT_TRUE(d.app->openSession(root / "garage"));
  d.waitForClouds();
  d.click("export/header");
  d.click("export/map");
  ASSERT_TRUE(d.app->state().file_dialog.open);
  typeInto(d, "filedialog/path", root.string(), true);
  ImGui::GetIO().MousePos = ImVec2(900, 880);  // off the widgets: no tooltip in the picture
  d.frames(3);
  EXPECT_TRUE(d.has("filedialog/entry/garage"));
  const char* env = std::getenv("MAPSTATION_FILE_DIALOG_SHOT");
  const fs::path shot = env && *env ? fs::path(env) : root / "file_dialog.png";
  d.captureWindow(shot.string());
  ASSERT_TRUE(fs::exists(shot));
  EXPECT_GT(fs::file_size(shot), 20000u);
}

}  // namespace
}  // namespace mapstation::gui
