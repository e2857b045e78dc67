#include "yaml_tree.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include "kestrel/loader.hpp"

namespace fs = std::filesystem;

namespace kestrel {

SourceLoc mark_loc(const std::string& file, const YAML::Mark& m) {
  SourceLoc l;
  l.file = file;
  l.line = m.line >= 0 ? m.line + 1 : 0;
  l.col = m.column >= 0 ? m.column + 1 : 0;
  return l;
}

SourceLoc TreeNode::loc() const { return yaml ? mark_loc(file, yaml.Mark()) : key_loc; }

namespace {

/// yaml-cpp keeps both entries of a key given twice and lookups see the
/// first, so a repeated parameter was silently half-ignored: every map of the
/// file, in lists too, is checked, and each repeat is an issue at its line.
void find_duplicate_keys(const YAML::Node& n, const std::string& file, std::vector<ConfigIssue>& issues) {
  if (n.IsMap()) {
    std::map<std::string, YAML::Mark> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.IsScalar() ? it->first.Scalar() : std::string();
      const auto [first, fresh] = seen.emplace(k, it->first.Mark());
      if (!fresh) {
        const SourceLoc at = mark_loc(file, first->second);
        issues.push_back({mark_loc(file, it->first.Mark()), "duplicate key '" + k + "' (first given at line " +
                                                                std::to_string(at.line) + "): remove one"});
      }
      find_duplicate_keys(it->second, file, issues);
    }
  } else if (n.IsSequence()) {
    for (const YAML::Node& e : n) find_duplicate_keys(e, file, issues);
  }
}

TreeNode build(const YAML::Node& n, const std::string& file, SourceLoc key_loc) {
  TreeNode t;
  t.yaml = n;
  t.file = file;
  t.key_loc = key_loc;
  if (n.IsMap()) {
    t.is_map = true;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (!t.children.count(k)) t.order.push_back(k);
      t.children[k] = build(it->second, file, mark_loc(file, it->first.Mark()));
    }
  }
  return t;
}

void merge_into(TreeNode& base, const TreeNode& over, bool top) {
  for (const auto& k : over.order) {
    const TreeNode& o = over.children.at(k);
    auto it = base.children.find(k);
    bool replace = it == base.children.end() || !o.is_map || !it->second.is_map;
    if (!replace && top && is_slot(k)) {
      const TreeNode* bp = it->second.child("plugin");
      const TreeNode* op = o.child("plugin");
      if (bp && op && bp->yaml.IsScalar() && op->yaml.IsScalar() && bp->yaml.Scalar() != op->yaml.Scalar())
        replace = true;
    }
    if (replace) {
      if (it == base.children.end()) base.order.push_back(k);
      base.children[k] = o;
    } else {
      merge_into(it->second, o, false);
    }
  }
}

TreeNode load_rec(const std::string& path, std::vector<ConfigIssue>& issues, std::set<std::string>& stack,
                  const SourceLoc& from) {
  // Without the error_code an include name the system refuses (longer than
  // NAME_MAX: found by fuzzing) threw filesystem_error out of the loader.
  std::error_code bad_name;
  const fs::path absolute = fs::absolute(path, bad_name);
  const std::string canon = bad_name ? path : fs::weakly_canonical(absolute, bad_name).string();
  TreeNode empty;
  empty.is_map = true;
  empty.file = canon;
  if (bad_name) {
    issues.push_back({from.file.empty() ? SourceLoc{path, 0, 0} : from,
                      "cannot read config file '" + path + "': " + bad_name.message()});
    return empty;
  }
  if (stack.count(canon)) {
    issues.push_back({from, "include cycle: '" + canon + "' includes itself"});
    return empty;
  }
  const SourceLoc at = from.file.empty() ? SourceLoc{canon, 0, 0} : from;
  std::ifstream in(canon);
  if (!in) {
    issues.push_back({at, "cannot read config file '" + canon + "'"});
    return empty;
  }
  // A directory opens as a stream and then throws std::ios_base::failure
  // out of the YAML reader (found by fuzzing: `include: ""` names the
  // including file's folder); /dev/zero or a FIFO would never end.
  std::error_code ec;
  if (!fs::is_regular_file(canon, ec)) {
    issues.push_back({at, "config file '" + canon + "' is not a regular file" +
                              (fs::is_directory(canon, ec) ? " (a directory: an empty include?)" : "")});
    return empty;
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(canon);
  } catch (const YAML::Exception& e) {
    issues.push_back({mark_loc(canon, e.mark), "YAML syntax error: " + e.msg});
    return empty;
  }
  if (root.IsNull()) return empty;
  find_duplicate_keys(root, canon, issues);
  if (!root.IsMap()) {
    issues.push_back({mark_loc(canon, root.Mark()), "a pipeline file must be a YAML map of sections"});
    return empty;
  }
  TreeNode self = build(root, canon, {canon, 1, 1});
  stack.insert(canon);
  TreeNode merged;
  merged.is_map = true;
  merged.file = canon;
  merged.yaml = root;
  if (const TreeNode* inc = self.child("include")) {
    std::vector<std::pair<std::string, SourceLoc>> files;
    if (inc->yaml.IsScalar()) {
      files.push_back({inc->yaml.Scalar(), inc->loc()});
    } else if (inc->yaml.IsSequence()) {
      for (const auto& e : inc->yaml)
        if (e.IsScalar()) files.push_back({e.Scalar(), mark_loc(canon, e.Mark())});
        else issues.push_back({mark_loc(canon, e.Mark()), "include: entries must be file names"});
    } else {
      issues.push_back({inc->loc(), "include: must be a file name or a list of file names"});
    }
    for (const auto& [f, l] : files) {
      const fs::path p = fs::path(f).is_absolute() ? fs::path(f) : fs::path(canon).parent_path() / f;
      merge_into(merged, load_rec(p.string(), issues, stack, l), true);
    }
    self.children.erase("include");
    self.order.erase(std::find(self.order.begin(), self.order.end(), "include"));
  }
  merge_into(merged, self, true);
  stack.erase(canon);
  return merged;
}

}  // namespace

TreeNode load_tree(const std::string& path, std::vector<ConfigIssue>& issues) {
  std::set<std::string> stack;
  return load_rec(path, issues, stack, SourceLoc{});
}

}  // namespace kestrel
