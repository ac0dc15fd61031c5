// Files for the viewer's dialogs and drag and drop: what a folder holds that the viewer
// opens, and opening it — a session, or a HID trace decoded on the fly.
#pragma once

#include <string>
#include <vector>

#include "sketch/session.hpp"

namespace sketch::viewer {

struct FileEntry {
  std::string name;
  bool folder = false;
};

// The folder's sub-folders, then its sessions (.jsonl) and traces (.hid.txt, .txt), each
// sorted by name; "..", first, unless at the root. Hidden files left out. Throws
// std::runtime_error when the folder cannot be read.
std::vector<FileEntry> list_folder(const std::string& folder);

// A session file, or a trace decoded (throws InputError / std::runtime_error naming the
// file and the problem in one line).
Session open_drawing(const std::string& path);

// `name` with `extension` appended unless it already ends in it (case-insensitive).
std::string with_extension(const std::string& name, const std::string& extension);

}  // namespace sketch::viewer
