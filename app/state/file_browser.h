#pragma once
// The file dialog's state (there is no native dialog library): the folder's listing with folders first,
// a filter by extension, the typed path, and what was chosen. One instance lives in the UI state;
// open() it, then draw_file_browser() (app/panels/panels.h) draws it every frame: parent / home /
// recent shortcuts, the path box, and an overwrite check when saving.
#include <string>
#include <vector>

namespace cagelab::app {

struct FileFilter {
  std::string label;                    ///< "Meshes (*.obj *.off *.ply)"
  std::vector<std::string> extensions;  ///< lower case with the dot; empty = every file
};

class FileBrowser {
 public:
  enum class Kind { OpenFile, SaveFile, ChooseFolder };

  /// Opens the dialog at `folder` (the current directory when empty or missing).
  void open(const std::string& title, Kind kind, const std::string& folder, std::vector<FileFilter> filters,
            const std::string& file_name = "");
  bool is_open() const { return open_; }
  void close() { open_ = false; }
  /// The confirmed path (absolute), valid after draw() returned true.
  const std::string& chosen() const { return chosen_; }
  /// The folder shown (for the next dialog).
  const std::string& folder() const { return folder_; }

  // For tests and scripts: the same steps the widgets take.
  void set_folder(const std::string& folder);
  const std::vector<std::string>& entries() const { return entries_; }  ///< names, folders end in '/'
  /// Accepts `text` typed in the path box (a file name in the folder, or a path); false with
  /// error() set when it cannot be used.
  bool accept(const std::string& text);
  const std::string& error() const { return error_; }

 private:
  friend bool draw_file_browser(FileBrowser& b, const std::vector<std::string>& recent_files);
  void refresh();
  bool matches_filter(const std::string& name) const;
  std::string title_;
  Kind kind_ = Kind::OpenFile;
  std::string folder_;
  std::vector<FileFilter> filters_;
  int filter_ = 0;
  std::string path_text_;
  std::vector<std::string> entries_;
  std::string chosen_;
  std::string error_;
  std::string overwrite_candidate_;
  bool open_ = false;
  bool popup_pending_ = false;
  bool show_hidden_ = false;
};

/// $HOME, or "/" without it.
std::string home_folder();

/// Filters used by the panels.
std::vector<FileFilter> mesh_filters();       ///< OBJ, OFF, PLY, then all files
std::vector<FileFilter> weights_filters();    ///< .txt
std::vector<FileFilter> camera_filters();     ///< .json
std::vector<FileFilter> scene_filters();      ///< FBX, glTF, GLB, Collada
std::vector<FileFilter> animation_filters();  ///< CageLab animations (.txt)
std::vector<FileFilter> session_filters();    ///< .cagelab

}  // namespace cagelab::app
