#include "curtain/app/output_files.hpp"

#include "curtain/app/recording.hpp"
#include "curtain/util/safe_write.hpp"

namespace curtain::app {

namespace {

// The name of `f` that is the same file as one of `other`'s, or "".
std::string shared_name(const CommandFile& f, const CommandFile& other) {
  std::vector<std::string> names{f.path};
  names.insert(names.end(), f.moved_to.begin(), f.moved_to.end());
  for (const std::string& name : names) {
    if (util::same_file(name, other.path)) return name;
  }
  return "";
}

}  // namespace

std::string clashing_files(const std::vector<CommandFile>& files) {
  for (std::size_t i = 0; i < files.size(); ++i) {
    for (std::size_t j = 0; j < files.size(); ++j) {
      const CommandFile &a = files[i], &b = files[j];
      if (i == j || a.path.empty() || b.path.empty() || !(a.written || b.written)) continue;
      if (j < i && a.moved_to.empty()) continue;  // that pair's paths were compared already
      const std::string name = shared_name(a, b);
      if (name.empty()) continue;
      const bool moved = name != a.path;
      const std::string first = moved ? a.option + "'s earlier file " + name : a.option;
      const std::string where =
          name == b.path ? (moved ? "" : " (" + name + ")") : " (" + name + " and " + b.path + ")";
      return first + " and " + b.option + " name the same file" + where + "; give each its own file";
    }
  }
  return "";
}

CommandFile recording_file(const std::string& path, int keep) {
  CommandFile f{"--record", path, true, {}};
  if (path.empty()) return f;
  for (int i = 1; i < keep; ++i) f.moved_to.push_back(rotated_name(path, i));
  return f;
}

}  // namespace curtain::app
