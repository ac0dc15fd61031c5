#include "core/files.hpp"

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <sstream>

#include "hid/decode.hpp"

namespace fs = std::filesystem;

namespace sketch::viewer {

namespace {

bool ends_with(std::string s, std::string e) {
  for (auto* x : {&s, &e})
    for (char& c : *x) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

}  // namespace

std::vector<FileEntry> list_folder(const std::string& folder) {
  std::error_code ec;
  std::vector<FileEntry> dirs, files;
  for (const auto& e : fs::directory_iterator(folder, fs::directory_options::skip_permission_denied, ec)) {
    const std::string n = e.path().filename().string();
    if (n.empty() || n[0] == '.') continue;
    std::error_code ec2;
    if (e.is_directory(ec2))
      dirs.push_back({n, true});
    else if (ends_with(n, ".jsonl") || ends_with(n, ".txt"))
      files.push_back({n, false});
  }
  if (ec) throw std::runtime_error(fmt::format("{}: {}", folder, ec.message()));
  auto by_name = [](const FileEntry& a, const FileEntry& b) { return a.name < b.name; };
  std::sort(dirs.begin(), dirs.end(), by_name);
  std::sort(files.begin(), files.end(), by_name);
  std::vector<FileEntry> out;
  if (fs::path(folder).lexically_normal() != fs::path("/")) out.push_back({"..", true});
  out.insert(out.end(), dirs.begin(), dirs.end());
  out.insert(out.end(), files.begin(), files.end());
  return out;
}

Session open_drawing(const std::string& path) { return hid::read_drawing_file(path); }

std::string with_extension(const std::string& name, const std::string& ext) {
  return ends_with(name, ext) ? name : name + ext;
}

}  // namespace sketch::viewer
