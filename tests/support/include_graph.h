#pragma once
// The project's include graph, read from the source tree, and the checks on
// it that tests/layering_test.cpp runs: module cycles and forbidden arrows
// between folders. A module is a header and its .cpp (foo.h + foo.cpp, and
// foo_test.cpp as a module of its own that nothing includes).

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace lego::test {

struct IncludeGraph {
  // file (relative to the source root) -> the project files it includes
  std::map<std::string, std::set<std::string>> includes;
};

// The module a file belongs to: its path without ".h" / ".cpp".
inline std::string ModuleOf(const std::string& file) {
  const size_t dot = file.rfind('.');
  return dot == std::string::npos ? file : file.substr(0, dot);
}

// The folder a file sits in, e.g. "sim/render".
inline std::string FolderOf(const std::string& file) {
  const size_t slash = file.rfind('/');
  return slash == std::string::npos ? "" : file.substr(0, slash);
}

// Every #include "..." of the .h and .cpp files under `folders` of `root`
// that names a file present in the tree (generated headers are not).
inline IncludeGraph ReadIncludeGraph(const std::filesystem::path& root,
                                     const std::vector<std::string>& folders) {
  namespace fs = std::filesystem;
  IncludeGraph graph;
  for (const std::string& folder : folders) {
    for (const auto& entry : fs::recursive_directory_iterator(root / folder)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
      const std::string file = fs::relative(entry.path(), root).generic_string();
      std::set<std::string>& out = graph.includes[file];
      std::ifstream in(entry.path());
      std::string line;
      while (std::getline(in, line)) {
        const size_t start = line.find_first_not_of(" \t");
        if (start == std::string::npos || line.compare(start, 10, "#include \"") != 0) continue;
        const size_t open = line.find('"', start);
        const size_t close = line.find('"', open + 1);
        if (close == std::string::npos) continue;
        const std::string target = line.substr(open + 1, close - open - 1);
        if (fs::exists(root / target)) out.insert(target);
      }
    }
  }
  return graph;
}

// Module -> modules it depends on (through any of its files), self-edges removed.
inline std::map<std::string, std::set<std::string>> ModuleGraph(const IncludeGraph& graph) {
  std::map<std::string, std::set<std::string>> modules;
  for (const auto& [file, targets] : graph.includes) {
    std::set<std::string>& out = modules[ModuleOf(file)];
    for (const std::string& t : targets) {
      if (ModuleOf(t) != ModuleOf(file)) out.insert(ModuleOf(t));
    }
  }
  return modules;
}

// The strongly connected components of more than one node (Tarjan), each
// sorted, in sorted order: empty exactly when the graph has no cycle.
inline std::vector<std::vector<std::string>> Cycles(
    const std::map<std::string, std::set<std::string>>& graph) {
  std::map<std::string, int> index, low;
  std::set<std::string> on_stack;
  std::vector<std::string> stack;
  std::vector<std::vector<std::string>> cycles;
  int next = 0;
  std::function<void(const std::string&)> visit = [&](const std::string& v) {
    index[v] = low[v] = next++;
    stack.push_back(v);
    on_stack.insert(v);
    const auto it = graph.find(v);
    if (it != graph.end()) {
      for (const std::string& w : it->second) {
        if (!index.count(w)) {
          visit(w);
          low[v] = std::min(low[v], low[w]);
        } else if (on_stack.count(w)) {
          low[v] = std::min(low[v], index[w]);
        }
      }
    }
    if (low[v] == index[v]) {
      std::vector<std::string> component;
      std::string w;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack.erase(w);
        component.push_back(w);
      } while (w != v);
      if (component.size() > 1) {
        std::sort(component.begin(), component.end());
        cycles.push_back(component);
      }
    }
  };
  for (const auto& [v, _] : graph) {
    if (!index.count(v)) visit(v);
  }
  std::sort(cycles.begin(), cycles.end());
  return cycles;
}

// A folder rule: files in `from` (a folder or a folder prefix ending in '/')
// may include only files in the folders listed in `may_include` (each also
// a folder, or a prefix ending in '/').
struct LayerRule {
  std::string from;
  std::vector<std::string> may_include;
};

inline bool FolderMatches(const std::string& folder, const std::string& pattern) {
  if (!pattern.empty() && pattern.back() == '/')
    return folder.rfind(pattern, 0) == 0 || folder + "/" == pattern;
  return folder == pattern;
}

// "file -> target" for every include that the first rule matching the file's
// folder does not allow (files no rule matches are unconstrained).
inline std::vector<std::string> ForbiddenIncludes(const IncludeGraph& graph,
                                                  const std::vector<LayerRule>& rules) {
  std::vector<std::string> bad;
  for (const auto& [file, targets] : graph.includes) {
    const std::string folder = FolderOf(file);
    const LayerRule* rule = nullptr;
    for (const LayerRule& r : rules) {
      if (FolderMatches(folder, r.from)) {
        rule = &r;
        break;
      }
    }
    if (!rule) continue;
    for (const std::string& t : targets) {
      const std::string to = FolderOf(t);
      const bool allowed = std::any_of(rule->may_include.begin(), rule->may_include.end(),
                                       [&](const std::string& p) { return FolderMatches(to, p); });
      if (!allowed) bad.push_back(file + " -> " + t);
    }
  }
  return bad;
}

}  // namespace lego::test
